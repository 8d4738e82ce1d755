#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| bot_host_fuzz::warehouse_trace(data));
