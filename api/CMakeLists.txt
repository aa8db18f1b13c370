# roboemu_api: the API edge that client and server share: absl <-> gRPC
# status, proto <-> core conversions, the names of the API's enums, the
# files that flags name.
add_library(roboemu_api
  field_checks.cc
  flag_files.cc
  grpc_status.cc
  job_states.cc
  json_text.cc
  model_conversions.cc
  names.cc
  query_conversions.cc
  text_fields.cc
  time_conversions.cc
  training_conversions.cc
  world_conversions.cc)
target_link_libraries(roboemu_api PUBLIC
  roboemu_core roboemu_proto gRPC::grpc++ protobuf::libprotobuf
  absl::status absl::statusor absl::strings absl::time)

foreach(name field_checks flag_files grpc_status job_states json_text
    model_conversions
    names query_conversions text_fields time_conversions training_conversions
    world_conversions)
  roboemu_add_test(api_${name}_test SOURCES ${name}_test.cc LIBS roboemu_api)
endforeach()
