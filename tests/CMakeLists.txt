# roboemu_testing: matchers, the in-process TestServer, temp dirs and the
# helper that runs the real roboemu-server binary.
add_library(roboemu_testing
  testing/server_process.cc
  testing/temp_dir.cc
  testing/test_server.cc)
target_link_libraries(roboemu_testing PUBLIC roboemu_server_lib GTest::gmock)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/testing/test_server_test.cc)
  roboemu_add_test(testing_test_server_test
    SOURCES testing/test_server_test.cc
    LIBS roboemu_testing)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/server_integration_test.cc)
  roboemu_add_test(integration_server_test
    SOURCES integration/server_integration_test.cc
    LIBS roboemu_testing)
  target_compile_definitions(integration_server_test PRIVATE
    ROBOEMU_SERVER_BINARY="$<TARGET_FILE:roboemu-server>")
  add_dependencies(integration_server_test roboemu-server)
endif()
