#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| bot_host_fuzz::sc2_response(data));
