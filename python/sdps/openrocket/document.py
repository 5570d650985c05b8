"""Reading an OpenRocket design file (``.ork``) into its XML tree.

An ``.ork`` is a ZIP archive holding ``rocket.ork`` (OpenRocket 12.03 and later), or
the XML itself, plain or gzip-compressed (older versions). The root element is
``<openrocket version="1.x" creator="OpenRocket ...">``; document versions 1.0 to
1.10 (OpenRocket 1.0 to 24.12) share the component elements this importer reads.
"""

from __future__ import annotations

import gzip
import io
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from sdps.errors import FileFormatError

#: The document versions whose component and simulation elements are read (OpenRocket 1.0 to 24.12).
SUPPORTED_VERSIONS = tuple(f"1.{minor}" for minor in range(0, 11))


def read_document(path: str | Path) -> ET.Element:
    """The ``<openrocket>`` root element of a design file (zipped, gzipped or plain XML)."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise FileFormatError(f"{path}: cannot be read ({exc.strerror or exc})") from exc
    if raw[:2] == b"PK":
        try:
            with zipfile.ZipFile(io.BytesIO(raw)) as archive:
                names = archive.namelist()
                inner = "rocket.ork" if "rocket.ork" in names else next(
                    (n for n in names if n.endswith((".ork", ".xml")) and not n.startswith("decals/")), None)
                if inner is None:
                    raise FileFormatError(f"{path}: a ZIP archive without rocket.ork (it holds {', '.join(names[:5])})")
                raw = archive.read(inner)
        except zipfile.BadZipFile as exc:
            raise FileFormatError(f"{path}: a damaged ZIP archive ({exc})") from exc
    elif raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except OSError as exc:
            raise FileFormatError(f"{path}: a damaged gzip file ({exc})") from exc
    try:
        root = ET.fromstring(raw)
    except ET.ParseError as exc:
        raise FileFormatError(f"{path}: not an OpenRocket design (XML error: {exc})") from exc
    if root.tag != "openrocket":
        raise FileFormatError(f"{path}: not an OpenRocket design (root element <{root.tag}>, expected <openrocket>)")
    version = root.get("version", "")
    if version not in SUPPORTED_VERSIONS:
        raise FileFormatError(
            f"{path}: OpenRocket document version {version or '(none)'}; expected one of "
            f"{SUPPORTED_VERSIONS[0]} to {SUPPORTED_VERSIONS[-1]}")
    if root.find("rocket") is None:
        raise FileFormatError(f"{path}: the design has no <rocket> element")
    return root
