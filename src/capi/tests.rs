//! The C ABI called from Rust: handles, strings and error codes.

use super::*;

#[test]
fn handles_strings_and_errors_from_rust() {
    let mut h = 0u64;
    // SAFETY: a NUL-terminated literal and a valid output.
    assert_eq!(
        unsafe { coax_case_builtin(c"ramasamy".as_ptr(), &mut h) },
        COAX_OK
    );
    let mut r = CoaxTrimResult::default();
    // SAFETY: a valid output.
    assert_eq!(unsafe { coax_trim(h, 0.014, 0.25, &mut r) }, COAX_OK);
    assert!((r.upper.cp - r.lower.cp).abs() < 1e-8 && (r.upper.ct + r.lower.ct - 0.014).abs() < 1e-8);
    let mut s: *mut c_char = std::ptr::null_mut();
    // SAFETY: a valid output.
    assert_eq!(unsafe { coax_single_json(h, 8.0, &mut s) }, COAX_OK);
    assert_eq!(coax_string_free(s), COAX_OK);
    assert_eq!(coax_string_free(s), COAX_ERROR_HANDLE, "double free is refused");
    assert_eq!(coax_case_free(h), COAX_OK);
    assert_eq!(coax_case_free(h), COAX_ERROR_HANDLE);
    // SAFETY: a valid output.
    assert_eq!(unsafe { coax_trim(h, 0.014, 0.25, &mut r) }, COAX_ERROR_HANDLE);
    // SAFETY: null pointers are checked before any use.
    assert_eq!(
        unsafe { coax_case_builtin(std::ptr::null(), &mut h) },
        COAX_ERROR_NULL
    );
    // SAFETY: as above.
    assert_eq!(
        unsafe { coax_case_builtin(c"ramasamy".as_ptr(), std::ptr::null_mut()) },
        COAX_ERROR_NULL
    );
    let bad = [0xffu8, 0xfe, 0];
    // SAFETY: a NUL-terminated byte string (not UTF-8 on purpose).
    assert_eq!(
        unsafe { coax_case_builtin(bad.as_ptr().cast(), &mut h) },
        COAX_ERROR_UTF8
    );
    // SAFETY: coax_last_error returns a live NUL-terminated string.
    let msg = unsafe { CStr::from_ptr(coax_last_error()) }
        .to_str()
        .unwrap()
        .to_string();
    assert!(msg.contains("name") && msg.contains("UTF-8"), "{msg}");
}

#[test]
fn the_vortex_coupling_is_selectable_through_the_c_abi() {
    // A case given as JSON with [coupling] model = "vortex":
    // trimmed, and not the paper's model's answer.
    let json = c"{\"rotor\": {\"blades\": 3, \"root_cutout\": 0.191, \"chord\": 0.088, \"stations\": 30, \"airfoil\": {\"kind\": \"linear\", \"lift_slope\": 5.73, \"cd\": [0.0087, -0.0216, 0.4]}}, \"coupling\": {\"model\": \"vortex\"}, \"operating\": {\"ct\": 0.012, \"z_over_d\": 0.25}}";
    let paper = c"{\"rotor\": {\"blades\": 3, \"root_cutout\": 0.191, \"chord\": 0.088, \"stations\": 30, \"airfoil\": {\"kind\": \"linear\", \"lift_slope\": 5.73, \"cd\": [0.0087, -0.0216, 0.4]}}, \"coupling\": {\"model\": \"paper\"}, \"operating\": {\"ct\": 0.012, \"z_over_d\": 0.25}}";
    let mut results = Vec::new();
    for text in [json, paper] {
        let mut h = 0u64;
        // SAFETY: NUL-terminated literals, a null base folder, a valid output.
        assert_eq!(
            unsafe { coax_case_from_json(text.as_ptr(), std::ptr::null(), &mut h) },
            COAX_OK
        );
        let mut r = CoaxTrimResult::default();
        // SAFETY: a valid output.
        assert_eq!(unsafe { coax_trim(h, 0.012, 0.25, &mut r) }, COAX_OK);
        assert!((r.upper.cp - r.lower.cp).abs() < 1e-8 && (r.upper.ct + r.lower.ct - 0.012).abs() < 1e-8);
        assert_eq!(coax_case_free(h), COAX_OK);
        results.push(r.lower.ct / r.upper.ct);
    }
    assert!((results[0] - results[1]).abs() > 0.01, "{results:?}");
}

/// The vortex case of the test above as JSON, at `stations` stations.
fn vortex_case_json(stations: usize) -> std::ffi::CString {
    let text = format!(
        "{{\"rotor\": {{\"blades\": 3, \"root_cutout\": 0.191, \"chord\": 0.088, \"stations\": {stations}, \"airfoil\": {{\"kind\": \"linear\", \"lift_slope\": 5.73, \"cd\": [0.0087, -0.0216, 0.4]}}}}, \"coupling\": {{\"model\": \"vortex\"}}, \"operating\": {{\"ct\": 0.012, \"z_over_d\": 0.25}}}}"
    );
    std::ffi::CString::new(text).unwrap()
}

#[test]
fn the_vortex_case_trims_at_every_station_count() {
    // The vortex case above (C_T 0.012, Z/d 0.25) with the midpoint edge
    // does not trim at 22, 26, 30, ..., 58 stations (both solves
    // NoProgress): the upper wake's edge K_u r_tip,u sits on a lower
    // station's midpoint there. With the area edge every count trims.
    let mut failed = Vec::new();
    for stations in 20..=80 {
        let json = vortex_case_json(stations);
        let mut h = 0u64;
        // SAFETY: a NUL-terminated string, a null base folder, a valid output.
        assert_eq!(
            unsafe { coax_case_from_json(json.as_ptr(), std::ptr::null(), &mut h) },
            COAX_OK
        );
        let mut r = CoaxTrimResult::default();
        // SAFETY: a valid output.
        let code = unsafe { coax_trim(h, 0.012, 0.25, &mut r) };
        if code == COAX_OK {
            assert!(
                (r.upper.cp - r.lower.cp).abs() < 1e-8 && (r.upper.ct + r.lower.ct - 0.012).abs() < 1e-8,
                "{stations} stations: trimmed, but not to torque balance and C_T 0.012"
            );
        } else {
            failed.push(stations);
        }
        assert_eq!(coax_case_free(h), COAX_OK);
    }
    assert!(
        failed.is_empty(),
        "did not trim at {} station counts: {failed:?}",
        failed.len()
    );
}
