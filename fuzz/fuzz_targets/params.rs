//! `Params::from_json_str` / `from_toml_str` on arbitrary text: never panic; whatever is
//! accepted validates and survives a JSON and a TOML round trip unchanged.
#![no_main]

use gait_core::onyshko_winter::Params;
use gait_core::GaitError;
use libfuzzer_sys::fuzz_target;

fn check(parsed: Result<Params, GaitError>) {
    match parsed {
        Ok(p) => {
            assert!(p.validate().is_ok(), "accepted but invalid: {p:?}");
            assert_eq!(
                Params::from_json_str(&p.to_json_string()).ok().as_ref(),
                Some(&p)
            );
            assert_eq!(
                Params::from_toml_str(&p.to_toml_string()).ok().as_ref(),
                Some(&p)
            );
        }
        Err(e) => {
            // Display must not panic either.
            let _ = e.to_string();
        }
    }
}

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        check(Params::from_json_str(text));
        check(Params::from_toml_str(text));
    }
});
