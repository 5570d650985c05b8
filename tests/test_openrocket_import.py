"""The OpenRocket importer (sdps.openrocket) against hand-computed placements, the file formats,
and OpenRocket's own stored results.

The synthetic designs below are written here from OpenRocket's document format (version 1.10);
the example designs of ../shared/validation/openrocket (GPL) are read where present, never copied.
"""

from __future__ import annotations

import gzip
import io
import math
import subprocess
import sys
import zipfile
from pathlib import Path

import pandas as pd
import pytest

import sdps
from sdps.openrocket import OrkImportWarning, import_ork

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "validation" / "openrocket"
needs_shared = pytest.mark.skipif(not SHARED.exists(), reason="../shared/validation/openrocket is absent")

# A 0.5 m rocket: ogive nose 0.1 m, body tube 0.4 m (r = 0.02 m), three fins at the aft end offset
# 5 mm forward, a motor tube flush with the aft end, a centring ring with automatic radii in the
# motor tube's middle, a 20 g mass 0.05 m from the body tube's top, and a parachute.
DESIGN = """<?xml version='1.0' encoding='utf-8'?>
<openrocket version="1.10" creator="OpenRocket 24.12">
  <rocket>
    <name>Test rocket</name>
    <motorconfiguration configid="cfg" default="true"><stage number="0" active="true"/></motorconfiguration>
    <subcomponents>
      <stage>
        <name>Sustainer</name>
        <subcomponents>
          <nosecone>
            <name>Nose</name>
            <finish>smooth</finish>
            <material type="bulk" density="1050.0">Polystyrene</material>
            <length>0.1</length><thickness>0.002</thickness><shape>ogive</shape><shapeparameter>1.0</shapeparameter>
            <aftradius>0.02</aftradius>
          </nosecone>
          <bodytube>
            <name>Body</name>
            <material type="bulk" density="680.0">Cardboard</material>
            <length>0.4</length><thickness>0.001</thickness><radius>auto 0.02</radius>
            <subcomponents>
              <trapezoidfinset>
                <name>Fins</name>
                <fincount>3</fincount>
                <axialoffset method="bottom">-0.005</axialoffset>
                <material type="bulk" density="680.0">Cardboard</material>
                <thickness>0.002</thickness><crosssection>square</crosssection><cant>0.0</cant>
                <rootchord>0.06</rootchord><tipchord>0.03</tipchord><sweeplength>0.02</sweeplength><height>0.04</height>
              </trapezoidfinset>
              <masscomponent>
                <name>Payload</name>
                <axialoffset method="top">0.05</axialoffset>
                <packedlength>0.02</packedlength><packedradius>0.01</packedradius><mass>0.02</mass>
              </masscomponent>
              <parachute>
                <name>Chute</name>
                <axialoffset method="top">0.1</axialoffset>
                <packedlength>0.04</packedlength><packedradius>0.01</packedradius>
                <cd>auto</cd>
                <material type="surface" density="0.067">Ripstop nylon</material>
                <deployevent>apogee</deployevent><deployaltitude>200.0</deployaltitude><deploydelay>1.0</deploydelay>
                <diameter>0.4</diameter><linecount>6</linecount><linelength>0.4</linelength>
                <linematerial type="line" density="0.0018">Cord</linematerial>
              </parachute>
              <centeringring>
                <name>Ring</name>
                <axialoffset method="bottom">-0.038</axialoffset>
                <material type="bulk" density="680.0">Cardboard</material>
                <length>0.004</length><outerradius>auto</outerradius><innerradius>auto</innerradius>
              </centeringring>
              <innertube>
                <name>Motor tube</name>
                <axialoffset method="bottom">0.0</axialoffset>
                <material type="bulk" density="680.0">Cardboard</material>
                <length>0.08</length><outerradius>0.0095</outerradius><thickness>0.0005</thickness>
                <clusterconfiguration>single</clusterconfiguration>
                <motormount>
                  <ignitionevent>automatic</ignitionevent><ignitiondelay>0.0</ignitiondelay><overhang>0.0</overhang>
                  <motor configid="cfg"><manufacturer>Test</manufacturer><designation>T10</designation>
                    <diameter>0.018</diameter><length>0.07</length><delay>3.0</delay></motor>
                </motormount>
              </innertube>
            </subcomponents>
          </bodytube>
        </subcomponents>
      </stage>
    </subcomponents>
  </rocket>
  <simulations>
    <simulation status="uptodate">
      <name>Windy</name>
      <conditions>
        <configid>cfg</configid>
        <launchrodlength>1.5</launchrodlength><launchintowind>false</launchintowind>
        <launchrodangle>5.0</launchrodangle><launchroddirection>45.0</launchroddirection>
        <windaverage>3.0</windaverage><windturbulence>0.0</windturbulence>
        <winddirection>3.141592653589793</winddirection>
        <launchaltitude>100.0</launchaltitude><launchlatitude>40.0</launchlatitude><launchlongitude>-105.0</launchlongitude>
        <geodeticmethod>flat</geodeticmethod><atmosphere model="isa"/><maxtime>600.0</maxtime>
      </conditions>
    </simulation>
  </simulations>
</openrocket>
"""

# A 10 N s test motor: 10 N for 1 s, 10 g of propellant in a 25 g motor.
MOTOR_ENG = """; test motor
T10 18 70 3 0.010 0.025 Test
0.0 10.0
1.0 10.0
1.01 0.0
"""


@pytest.fixture()
def design(tmp_path: Path) -> tuple[Path, Path]:
    ork = tmp_path / "test.ork"
    with zipfile.ZipFile(ork, "w") as z:
        z.writestr("rocket.ork", DESIGN)
    eng = tmp_path / "T10.eng"
    eng.write_text(MOTOR_ENG)
    return ork, eng


def by_name(imported) -> dict:
    return {c["name"]: c for c in imported.case["vehicle"]["components"]}


def test_components_sit_where_openrocket_places_them(design):
    ork, eng = design
    c = by_name(import_ork(ork, motor=eng))
    # Stacked: the body tube starts where the nose ends.
    assert c["body"]["position_m"] == pytest.approx(0.1, abs=1e-12)
    # "bottom" -0.005: aft ends aligned, 5 mm forward: 0.1 + 0.4 - 0.06 - 0.005.
    assert c["fins"]["position_m"] == pytest.approx(0.435, abs=1e-12)
    assert c["fins"]["body_diameter_m"] == pytest.approx(0.04)
    # A mass component's mass sits at the middle of its packed length: 0.1 + 0.05 + 0.01.
    assert c["payload"]["position_m"] == pytest.approx(0.16, abs=1e-12)
    # The motor tube flush with the aft end; the ring 38 mm forward of the aft end with the body's
    # inner radius (0.02 - 0.001) outside and the motor tube's outer radius inside (OpenRocket's
    # automatic radii of a centring ring: CenteringRing.getOuterRadius / getInnerRadius).
    assert c["motor_tube"]["position_m"] == pytest.approx(0.42, abs=1e-12)
    assert c["ring"]["position_m"] == pytest.approx(0.5 - 0.004 - 0.038, abs=1e-12)
    assert c["ring"]["outer_diameter_m"] == pytest.approx(0.038)
    assert c["ring"]["inner_diameter_m"] == pytest.approx(0.019)
    # The parachute's packed mass: canopy area x 0.067 kg/m^2 + 6 lines x 0.4 m x 0.0018 kg/m.
    assert c["chute"]["mass_kg"] == pytest.approx(math.pi * 0.2 ** 2 * 0.067 + 6 * 0.4 * 0.0018, rel=1e-12)


def _variant(tmp_path: Path, name: str, *replacements: tuple[str, str]) -> Path:
    """The synthetic design with some of its XML replaced (each replacement must apply)."""
    text = DESIGN
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / f"{name}.ork"
    path.write_text(text)
    return path


def test_shoulders_fin_tabs_and_shared_overrides_weigh_what_openrocket_counts(design, tmp_path):
    _, eng = design
    fins = "<rootchord>0.06</rootchord>"
    nose = "<aftradius>0.02</aftradius>"
    shoulder = "<aftshoulderradius>0.019</aftshoulderradius><aftshoulderlength>0.03</aftshoulderlength>"
    buttons = ("<railbutton><name>Button</name><instancecount>2</instancecount>"
               "<instanceseparation>0.2</instanceseparation><axialoffset method='top'>0.1</axialoffset>"
               "<overridemass>0.004</overridemass><overridesubcomponentsmass>false</overridesubcomponentsmass>"
               "<material type='bulk' density='1420.0'>Delrin</material><outerdiameter>0.01</outerdiameter>"
               "<innerdiameter>0.006</innerdiameter><height>0.008</height><baseheight>0.002</baseheight>"
               "<flangeheight>0.002</flangeheight></railbutton>")
    ork = _variant(tmp_path, "masses",
                   (fins, "<tabheight>0.01</tabheight><tablength>0.04</tablength>"
                          "<tabposition relativeto='center'>0.005</tabposition>"
                          "<tabposition relativeto='middle'>0.005</tabposition>" + fins),
                   (nose, nose + shoulder + "<aftshoulderthickness>0.001</aftshoulderthickness>"),
                   ("<masscomponent>", buttons + "<masscomponent>"))
    budget = {r["name"]: r for r in sdps.vehicle.budget(import_ork(ork, motor=eng).case)["components"]}
    # Fin tabs (FinSet.calculateCM): per fin a 0.04 x 0.01 m rectangle, full 2 mm thickness, of the
    # fins' 680 kg/m^3, centred 5 mm aft of the root's middle: 0.435 + 0.03 + 0.005 = 0.47 m, its
    # centre 5 mm below the 0.02 m body surface; the three together on the axis.
    tabs = [r for n, r in budget.items() if n.startswith("fins_tab")]
    assert len(tabs) == 3
    assert sum(r["mass_kg"] for r in tabs) == pytest.approx(3 * 0.04 * 0.01 * 0.002 * 680.0, rel=1e-12)
    assert all(r["cg_station_m"] == pytest.approx(0.47, abs=1e-12) for r in tabs)
    comps = by_name(import_ork(ork, motor=eng))
    assert math.hypot(comps["fins_tab_2"]["offset_y_m"], comps["fins_tab_2"]["offset_z_m"]) == pytest.approx(0.015)
    # A shoulder is a ring from its radius to radius - thickness (Transition.calculateProperties):
    # pi (0.019^2 - 0.018^2) 0.03 m x 1050 kg/m^3, its middle 15 mm aft of the nose's base.
    ring = budget["nose_aft_shoulder"]
    assert ring["mass_kg"] == pytest.approx(math.pi * (0.019 ** 2 - 0.018 ** 2) * 0.03 * 1050.0, rel=1e-12)
    assert ring["cg_station_m"] == pytest.approx(0.115, abs=1e-12)
    # The override of a set of instances is the whole set's (RailButton's mass covers its instances).
    assert budget["button_1"]["mass_kg"] + budget["button_2"]["mass_kg"] == pytest.approx(0.004, rel=1e-12)
    # A shoulder of zero thickness has no volume: no mass (it was a solid plug).
    hollow = _variant(tmp_path, "hollow", (nose, nose + shoulder + "<aftshoulderthickness>0.0</aftshoulderthickness>"))
    assert not any("shoulder" in c["name"] for c in import_ork(hollow, motor=eng).case["vehicle"]["components"])


def test_a_free_form_fin_set_is_placed_by_its_root_chord(design, tmp_path):
    # OpenRocket's length of a free-form fin set is its root chord (first to last point), so "bottom"
    # puts the root's trailing edge (x = 0.05) at the tube's aft end less 5 mm, whatever the outline
    # does aft of it (here it reaches x = 0.07): 0.5 - 0.005 - 0.05.
    _, eng = design
    old = ("<thickness>0.002</thickness><crosssection>square</crosssection><cant>0.0</cant>\n"
           "                <rootchord>0.06</rootchord><tipchord>0.03</tipchord><sweeplength>0.02</sweeplength>"
           "<height>0.04</height>")
    new = ("<thickness>0.002</thickness><finpoints><point x='0.0' y='0.0'/><point x='0.02' y='0.04'/>"
           "<point x='0.07' y='0.04'/><point x='0.07' y='0.01'/><point x='0.05' y='0.0'/></finpoints>")
    ork = _variant(tmp_path, "freeform", ("<trapezoidfinset>", "<freeformfinset>"),
                   ("</trapezoidfinset>", "</freeformfinset>"), (old, new))
    assert by_name(import_ork(ork, motor=eng))["fins"]["position_m"] == pytest.approx(0.445, abs=1e-12)


def test_launch_conditions_motor_and_recovery(design):
    ork, eng = design
    imported = import_ork(ork, motor=eng)
    case = imported.case
    assert case["launch"]["rail"] == {"length_m": 1.5, "elevation_deg": 85.0, "azimuth_deg": 45.0}
    assert (case["launch"]["latitude_deg"], case["launch"]["elevation_m"]) == (40.0, 100.0)
    # OpenRocket's wind direction is where the wind comes from (pi rad: from the south).
    assert case["environment"]["wind"] == {"speed_m_s": 3.0, "from_deg": pytest.approx(180.0)}
    m = case["motor"]
    # The motor's aft end at the mount's aft end (no overhang), its CG at half its length.
    assert m["nozzle_exit_station_m"] == pytest.approx(0.5)
    assert m["propellant_cg_station_m"] == pytest.approx(0.5 - 0.035)
    # The hardware: the curve file's loaded less propellant mass, which the core adds at the motor
    # (not a component of the import, so a hand-written case gets it as well).
    assert "motor_hardware" not in by_name(imported) and "hardware_mass_kg" not in m
    from sdps.vehicle import budget

    hardware = [c for c in budget(case)["components"] if c["name"] == "motor hardware"]
    assert len(hardware) == 1 and hardware[0]["mass_kg"] == pytest.approx(0.015, rel=1e-12)
    chute = case["recovery"]["parachutes"][0]
    assert chute["trigger"] == "apogee" and chute["delay_s"] == 1.0
    assert chute["cd"] == 0.8  # OpenRocket's automatic parachute CD


def test_zipped_gzipped_and_plain_xml_import_alike(design, tmp_path):
    ork, eng = design
    plain = tmp_path / "plain.ork"
    plain.write_text(DESIGN)
    gz = tmp_path / "gz.ork"
    gz.write_bytes(gzip.compress(DESIGN.encode()))
    cases = [import_ork(p, motor=eng).case for p in (ork, plain, gz)]
    assert cases[0] == cases[1] == cases[2]


@pytest.mark.parametrize("content, expected", [
    (b"not xml at all", "not an OpenRocket design"),
    (b"<rocket/>", "root element <rocket>"),
    (b'<openrocket version="2.0"><rocket/></openrocket>', "document version 2.0"),
    (b"PK\x03\x04garbage", "damaged ZIP"),
])
def test_bad_files_get_one_line(tmp_path, content, expected):
    p = tmp_path / "bad.ork"
    p.write_bytes(content)
    with pytest.raises(sdps.FileFormatError) as err:
        import_ork(p)
    assert expected in str(err.value) and "\n" not in str(err.value)


def test_toml_case_flies_as_the_dict(design, tmp_path):
    ork, eng = design
    imported = import_ork(ork, motor=eng)
    path = tmp_path / "case.toml"
    path.write_text(imported.to_toml())
    assert "# OpenRocket: Sustainer / Body / Fins" in path.read_text()
    a = sdps.simulate(imported.case, record=False).summary
    b = sdps.simulate(path, record=False).summary
    # The file rounds every value to 12 significant digits (for readability): a smooth flight moves
    # by ~1e-12 relative, far inside 1e-8.
    assert a["apogee_agl_m"] == pytest.approx(b["apogee_agl_m"], rel=1e-8) and a["apogee_agl_m"] > 10


def motor_database(tmp_path: Path, eng: Path) -> Path:
    """A one-motor database in the layout of ../shared/motors (index.csv + manufacturer folders)."""
    folder = tmp_path / "motors"
    (folder / "Test").mkdir(parents=True)
    (folder / "Test" / "Test_T10.eng").write_text(eng.read_text())
    (folder / "index.csv").write_text(
        "manufacturer,designation,common_name,diameter_mm,length_mm,total_mass_kg,propellant_mass_kg,digest,file,"
        "cg_x_m\nTest,T10,T10,18,70,0.025,0.010,abc,Test/Test_T10.eng,0.035\n")
    return folder


def test_ork_path_flies_directly_with_the_database_motor(design, tmp_path, monkeypatch):
    ork, eng = design
    monkeypatch.setenv("SDPS_MOTOR_DIR", str(motor_database(tmp_path, eng)))
    direct = sdps.simulate(ork, record=False).summary
    given = sdps.simulate(import_ork(ork, motor=eng).case, record=False).summary
    assert direct["apogee_agl_m"] == pytest.approx(given["apogee_agl_m"], rel=1e-12)


def test_what_cannot_be_flown_is_named(design, tmp_path, monkeypatch):
    ork, eng = design
    monkeypatch.setenv("SDPS_MOTOR_DIR", str(motor_database(tmp_path, eng)))
    # Pods are flown ([[vehicle.pods]]); a pod set inside a pod is not, and is named.
    pods = tmp_path / "pods.ork"
    inner = ("<podset><name>Inner pods</name><axialoffset method=\"top\">0.0</axialoffset><subcomponents>"
             "<bodytube><name>Inner tube</name><length>0.05</length><radius>0.005</radius>"
             "<thickness>0.0005</thickness><material type=\"bulk\" density=\"680\">Cardboard</material>"
             "</bodytube></subcomponents></podset>")
    pods.write_text(DESIGN.replace("<subcomponents>\n              <trapezoidfinset>",
                                   "<subcomponents>\n              <podset><name>Side pods</name>"
                                   "<axialoffset method=\"top\">0.0</axialoffset><subcomponents>"
                                   "<bodytube><name>Pod tube</name><length>0.1</length><radius>0.01</radius>"
                                   "<thickness>0.0005</thickness>"
                                   "<material type=\"bulk\" density=\"680\">Cardboard</material>"
                                   f"<subcomponents>{inner}</subcomponents></bodytube>"
                                   "</subcomponents></podset>\n"
                                   "              <trapezoidfinset>", 1))
    with pytest.warns(OrkImportWarning, match="Side pods / Pod tube / Inner pods: a pod set inside pod set"):
        sdps.load_case(pods)


def test_a_missing_motor_names_the_way_out(design, monkeypatch):
    ork, _ = design
    monkeypatch.setattr("sdps.openrocket.motors.motor_dirs", lambda: [])
    with pytest.raises(sdps.InputError, match="--motor FILE"):
        import_ork(ork)


def test_cli_import_and_run(design, tmp_path):
    ork, eng = design
    out = tmp_path / "case.toml"
    run = [sys.executable, "-m", "sdps"]
    r = subprocess.run(run + ["import", str(ork), "--motor", str(eng), "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert out.exists() and "wrote" in r.stdout
    r = subprocess.run(run + ["run", str(ork), "--motor", str(eng), "--no-files"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "Apogee" in r.stdout
    r = subprocess.run(run + ["run", str(out), "--motor", str(eng), "--no-files"], capture_output=True, text=True)
    assert r.returncode == 2 and "apply to OpenRocket designs" in r.stderr


# -- against OpenRocket's stored results ------------------------------------------------------------

#: The designs whose launch mass sdps can express, a staged one as its stack at the launch (the other two
#: carry motors in pods, named in the notes; test_every_other_design_says_why_it_is_not_compared checks the list).
MASS_COMPARABLE = ["3d-printable-nose-cone-and-fins", "a-simple-model-rocket", "airstart-timing", "arc-payload-rocket",
                   "base-drag-hack-short-wide", "chute-release", "clustered-motors", "deployable-payload",
                   "dual-parachute-deployment", "parallel-booster-staging", "pods-airframes-and-winglets",
                   "pods-powered-with-recovery-deployment", "simulation-extensions", "simulation-scripting",
                   "three-stage-low-power-rocket", "tube-fin-rocket", "two-stage-high-power-rocket"]
#: Notes that mean the imported vehicle is not the whole one OpenRocket weighed.
NOT_THE_WHOLE_VEHICLE = ("stages:", "pods are not flown", "cluster configuration", "not flown by sdps yet",
                         "motors in the configuration", "no motor in the selected configuration")


def stored_launch_values(design: str) -> list[tuple[int, float, float]]:
    """(simulation number, mass kg, CG m) at t = 0 of every simulation stored inside the design."""
    from sdps.openrocket.document import read_document

    out = []
    for i, sim in enumerate(read_document(SHARED / "ork" / f"{design}.ork").iter("simulation"), start=1):
        branch = sim.find("flightdata/databranch")
        point = None if branch is None else next(branch.iter("datapoint"), None)
        if point is None:
            continue
        row = dict(zip(branch.get("types").split(","), (float(x) for x in point.text.split(","))))
        assert row["Time"] == 0.0, (design, i)
        out.append((i, row["Mass"], row["CG location"]))
    return out


@needs_shared
@pytest.mark.parametrize("design", MASS_COMPARABLE)
def test_launch_mass_and_cg_match_openrocket(design):
    # OpenRocket's launch mass and CG, stored at t = 0 in every simulation of the design (3 decimals:
    # 0.065 kg, 0.248 m): the components' masses from their materials, the shoulders, fin tabs,
    # overrides (dual-parachute-deployment's stage overrides its total; chute-release's rail buttons
    # share one override) and the motor from the database. Tolerance: the rounding's half step,
    # +-0.5 g and +-0.5 mm, plus 0.1 g and 0.1 mm for OpenRocket's 128-slice integration of the shells
    # against sdps's (0.007 g and 0.01 mm on base-drag-hack's blunt ellipsoid nose). The largest
    # differences left are 0.49 g (a-simple-model-rocket with the A8, 64.51 g against 0.065 kg) and
    # 0.48 mm (simulation-extensions, 1.6415 m against 1.642 m): within the rounding.
    stored = stored_launch_values(design)
    assert stored, design
    for i, mass_kg, cg_m in stored:
        imported = import_ork(SHARED / "ork" / f"{design}.ork", simulation=i)
        assert not any(k in n for n in imported.notes for k in NOT_THE_WHOLE_VEHICLE), (design, i, imported.notes)
        report = sdps.vehicle.budget(imported.case)["ignition"]
        assert report["mass_kg"] == pytest.approx(mass_kg, abs=0.0005 + 0.0001), (design, i)
        assert report["cg_station_m"] == pytest.approx(cg_m, abs=0.0005 + 0.0001), (design, i)


@needs_shared
def test_every_other_design_says_why_it_is_not_compared():
    # A design left out of the mass comparison is one whose notes name what sdps leaves out of the
    # vehicle (pods, a cluster), or a staged one; every design stores its launch values.
    for ork in sorted((SHARED / "ork").glob("*.ork")):
        assert stored_launch_values(ork.stem), ork.stem
        imported = import_ork(ork)
        notes = imported.notes
        # A staged design's budget is the stack at the launch, the motors above loaded and unlit.
        partial = any(k in n for n in notes for k in NOT_THE_WHOLE_VEHICLE)
        assert partial == (ork.stem not in MASS_COMPARABLE), (ork.stem, notes)


def test_a_damaged_design_is_an_error_or_a_case_never_a_traceback(design, tmp_path):
    # Real team files lack optional tags and carry odd values: every element of the synthetic design
    # removed in turn, and every text value replaced by "12 mm?", must import or raise one SdpsError
    # line naming what is wrong, never another exception (99 elements, 198 variants).
    import xml.etree.ElementTree as ET

    ork, eng = design
    base = ET.fromstring(DESIGN)
    paths: list[list[int]] = []

    def walk(el, path):
        for i, child in enumerate(list(el)):
            paths.append(path + [i])
            walk(child, path + [i])

    walk(base, [])
    for path in paths:
        for mode in ("drop", "garble"):
            root = ET.fromstring(DESIGN)
            parent = root
            for i in path[:-1]:
                parent = list(parent)[i]
            el = list(parent)[path[-1]]
            if mode == "drop":
                parent.remove(el)
            elif len(el) == 0 and el.text:
                el.text = "12 mm?"
            else:
                continue
            damaged = tmp_path / "damaged.ork"
            damaged.write_bytes(ET.tostring(root))
            try:
                import_ork(damaged, motor=eng)
            except sdps.SdpsError as exc:
                assert "\n" not in str(exc), (mode, el.tag, str(exc))


def test_a_teams_curve_without_masses_is_an_error_naming_the_key(design, tmp_path):
    # A static-fire CSV (time, thrust; no mass column): flown with zero propellant and no case it
    # would climb far too high; the core refuses it in one line that names the key to give.
    ork, _ = design
    csv = tmp_path / "static-fire.csv"
    csv.write_text("time_s,thrust_n\n0,0\n0.05,30\n1.0,25\n1.1,0\n")
    r = subprocess.run([sys.executable, "-m", "sdps", "run", str(ork), "--motor", str(csv), "--no-files"],
                       capture_output=True, text=True)
    assert r.returncode == 2, r.stdout
    assert "motor.propellant_mass_kg: missing" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
