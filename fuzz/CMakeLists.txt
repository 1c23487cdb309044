# One libFuzzer target per reader of user files; scripts/fuzz.sh runs them
# over the seed corpora in corpus/.
foreach(target scenario assembly calibration msh)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE demix)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
