//! The tabulated-polar reader on arbitrary bytes: a table or a typed error,
//! never a panic; a table that parses interpolates to finite values.
#![no_main]

use coax_bemt::models::TabulatedPolar;
use coax_bemt::traits::Polar;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(p) = TabulatedPolar::<f64>::parse(text) else { return };
    for i in -40..=40 {
        let a = i as f64 * 0.1;
        assert!(p.cl(a).is_finite() && p.cd(a).is_finite());
    }
});
