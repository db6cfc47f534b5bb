// Compiled by ctest with clang++ and arm-none-eabi-g++ (see CMakeLists.txt): all generated test
// codecs, every member template instantiated, under the project's strict warning set.

#include "codec_exercise.hpp"

int compile_check_entry();

int compile_check_entry() { return mu::dbc_test::exercise_all_generated_codecs(); }
