#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| bot_host_fuzz::microrts_map(data));
