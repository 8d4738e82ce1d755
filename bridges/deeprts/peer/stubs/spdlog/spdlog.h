// bot-host stub of spdlog for the Deep RTS peer: the engine core only logs warnings.
#pragma once
#define SPDLOG_WARN(...) ((void)0)
