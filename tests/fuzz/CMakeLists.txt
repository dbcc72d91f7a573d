# libFuzzer harnesses (the fuzz preset: clang-14, -fsanitize=fuzzer,address,undefined). Each
# takes bytes as the file or command line a user could give and must never crash, hang or
# leak; a refusal (the parsers' exceptions) is the expected answer to garbage.
foreach(name phantom session measurements cli)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE needlelab_core needlelab_cli)
  target_compile_definitions(fuzz_${name} PRIVATE NEEDLELAB_PHANTOM_DIR="${NEEDLELAB_PHANTOM_DIR}")
  needlelab_target_options(fuzz_${name})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
