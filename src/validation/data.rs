//! The embedded data files (`validation/data/`), so that `coax-bemt
//! validate` runs anywhere.

/// Harrington rotor 1, coaxial, 500 ft/s.
pub const R1_COAX: &str = include_str!("../../validation/data/harrington/R1_coax_500.csv");
/// Harrington rotor 1, single upper, 500 ft/s.
pub const R1_SINGLE_UPPER: &str = include_str!("../../validation/data/harrington/R1_single_upper_500.csv");
/// Harrington rotor 1, single lower, 500 ft/s.
pub const R1_SINGLE_LOWER: &str = include_str!("../../validation/data/harrington/R1_single_lower_500.csv");
/// Harrington rotor 2, coaxial, 392 ft/s.
pub const R2_COAX: &str = include_str!("../../validation/data/harrington/R2_coax_392.csv");
/// Harrington rotor 2, single lower, 262 ft/s.
pub const R2_SINGLE_262: &str = include_str!("../../validation/data/harrington/R2_single_lower_262.csv");
/// Harrington rotor 2, single lower, 392 ft/s.
pub const R2_SINGLE_392: &str = include_str!("../../validation/data/harrington/R2_single_lower_392.csv");
/// CCBlade.jl hover regression.
pub const CCBLADE: &str = include_str!("../../validation/data/ccblade-hover/ramasamy_3blade_hover.csv");
/// NACA 0012 polar (CCBlade format).
pub const NACA0012: &str = include_str!("../../validation/data/airfoils/naca0012v2.txt");
/// T-Motor coaxial measurements.
pub const TMOTOR_COAX: &str = include_str!("../../validation/data/tmotor28/tmotor28_coaxial_data.csv");
/// T-Motor single-rotor measurements.
pub const TMOTOR_SINGLE: &str = include_str!("../../validation/data/tmotor28/tmotor28_data.csv");
/// GOE 408 polar (AeroDyn).
pub const GOE408: &str = include_str!("../../validation/data/tmotor28/GOE_408.dat");
/// GOE 450 polar (AeroDyn).
pub const GOE450: &str = include_str!("../../validation/data/tmotor28/GOE_450.dat");
/// NACA 4412 polar (AeroDyn).
pub const NACA4412: &str = include_str!("../../validation/data/tmotor28/NACA_4412.dat");
