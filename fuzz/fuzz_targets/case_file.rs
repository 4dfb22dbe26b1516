//! The case-file parser and builder on arbitrary bytes: any input gives a
//! case or a typed error, never a panic. Cases that build are solved at one
//! point with a small sweep cap, which must not panic either.
#![no_main]

use coax_bemt::case::CaseFile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    // The same bytes as JSON (the embedding APIs' case format), then TOML.
    let _ = CaseFile::from_json(text).map(|f| f.build());
    let Ok(file) = CaseFile::from_toml(text) else { return };
    let Ok(mut case) = file.build() else { return };
    // Keep each run short: few stations' worth of work per input.
    case.settings.coupling.max_sweeps = 50;
    case.settings.trim.max_iterations = 5;
    case.settings.newton.max_iterations = 8;
    let (ct, z) = (case.ct[0], case.z_over_d[0]);
    if case.coaxial.upper.grid().len() + case.coaxial.lower.grid().len() > 400 {
        return;
    }
    if let Ok(t) = case.coaxial.trim(ct, z, case.climb_ratio, &case.settings) {
        
        assert!(t.solution.is_finite());
    }
});
