// A fuzz target: one function that takes any bytes and must either accept
// them or throw snowfx::InputError (the one-line "file: path: what" error);
// any other exception, a crash or a sanitizer report is a bug. The same
// target links with libFuzzer (clang -fsanitize=fuzzer, SNOWFX_FUZZ_ENGINE=
// libfuzzer) or with fuzz_driver.cpp, a deterministic mutation driver that
// runs in CI under ASan + UBSan for a bounded time (tests/fuzz/extra.cmake).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

// Tokens the driver splices into inputs (keys, keywords, awkward numbers).
const std::vector<std::string>& fuzz_dictionary();
