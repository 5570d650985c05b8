//! The integration tests of sdps-core, one module per subject, built as one test binary (one
//! link instead of one per file). Run one subject with `cargo test -p sdps-core --test suite <module>::`.

mod aero_components;
mod aero_estimate;
mod aero_fins;
mod aero_guides;
mod aero_nose_drag;
mod aero_rates;
mod aero_sources;
mod aero_tables;
mod bounds;
mod build_caches;
mod curve_motor_mass;
mod dynamics_physics;
mod env_reference;
mod fin_components;
mod flight_reference;
mod golden;
mod history_columns;
mod hybrid_motor;
mod integrators;
mod launch_tipoff;
mod layering;
mod mass_model;
mod montecarlo;
mod motor_database;
mod motor_sets;
mod nasa_check_cases;
mod parallel_stages;
mod pods;
mod propulsion_models;
mod rosenbrock;
mod staging;
mod turbulence;
mod vehicle_config;
mod vehicle_mass;
mod warnings;
