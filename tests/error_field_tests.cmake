# Tests of RandomErrorField (domain/error_field.hpp, docs/error_model.md): statistics of the
# random error, determinism, pass-through of the base; included from tests/CMakeLists.txt.
# The cost measurement is hidden ("[.benchmark]"): build/bin/error_field_tests "[.benchmark]".
add_executable(error_field_tests ${CMAKE_CURRENT_LIST_DIR}/error_field_tests.cpp)
target_link_libraries(error_field_tests PRIVATE meander_domain Catch2::Catch2WithMain meander_options)
add_test(NAME error_field_tests COMMAND error_field_tests)
