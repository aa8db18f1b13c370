# roboemu_proto: the public gRPC API (package roboemu.v1), generated C++.
add_library(roboemu_proto
  roboemu/v1/types.proto
  roboemu/v1/trainer.proto
  roboemu/v1/emulators.proto
  roboemu/v1/simulator.proto
  # The standard health protocol, for `roboemu health` (deploy/).
  grpc/health/v1/health.proto)
target_link_libraries(roboemu_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(roboemu_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
# Generated code is not ours to keep warning-free.
target_compile_options(roboemu_proto PRIVATE -Wno-unused-parameter)
protobuf_generate(TARGET roboemu_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR})
protobuf_generate(TARGET roboemu_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR})
