# Fuzz targets (LLVMFuzzerTestOneInput) of the request decoders, the model
# text reader, the CLI's CSV reader and the size of what listings return
# (listing); their corpus is corpus/<target>/.
#   every build:      fuzz_<target>_corpus (CTest) replays the committed
#                     corpus, fuzz_<target>_generated the generator's seeds
#   ROBOEMU_FUZZ=ON:  fuzz_<target>, the libFuzzer binaries (scripts/fuzz.sh)
add_library(roboemu_fuzz_models STATIC fixed_models.cc)
target_link_libraries(roboemu_fuzz_models PUBLIC roboemu_core)
add_library(roboemu_fuzz_jobs STATIC fuzz_jobs.cc)
target_link_libraries(roboemu_fuzz_jobs PUBLIC roboemu_server_lib)

set(fuzz_targets start_job query emulator_text csv listing)
set(fuzz_libs_start_job roboemu_fuzz_jobs)
set(fuzz_libs_listing roboemu_fuzz_jobs roboemu_fuzz_models)
set(fuzz_libs_query roboemu_server_lib roboemu_fuzz_models)
set(fuzz_libs_emulator_text roboemu_core)
set(fuzz_libs_csv roboemu_client_lib)

# Seeds made with the real code; see make_corpus.cc.
add_executable(roboemu_fuzz_make_corpus make_corpus.cc)
target_link_libraries(roboemu_fuzz_make_corpus PRIVATE
  roboemu_client_lib roboemu_fuzz_models roboemu_proto)
set(generated_corpus ${CMAKE_CURRENT_BINARY_DIR}/generated_corpus)
add_test(NAME fuzz_make_corpus
  COMMAND roboemu_fuzz_make_corpus ${generated_corpus})
set_tests_properties(fuzz_make_corpus PROPERTIES
  FIXTURES_SETUP fuzz_generated_corpus)

foreach(target ${fuzz_targets})
  add_executable(fuzz_${target}_replay ${target}_fuzzer.cc replay_main.cc)
  target_link_libraries(fuzz_${target}_replay PRIVATE ${fuzz_libs_${target}})
  add_test(NAME fuzz_${target}_corpus
    COMMAND fuzz_${target}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  add_test(NAME fuzz_${target}_generated
    COMMAND fuzz_${target}_replay ${generated_corpus}/${target})
  set_tests_properties(fuzz_${target}_corpus fuzz_${target}_generated
    PROPERTIES TIMEOUT 300)
  set_tests_properties(fuzz_${target}_generated PROPERTIES
    FIXTURES_REQUIRED fuzz_generated_corpus)
  if(ROBOEMU_FUZZ)
    add_executable(fuzz_${target} ${target}_fuzzer.cc)
    target_link_libraries(fuzz_${target} PRIVATE ${fuzz_libs_${target}})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
