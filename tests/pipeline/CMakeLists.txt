# The build pipeline's steps without the CLI (plan, solve, store, assemble, resume).
if(NOT TARGET hjtab_pipeline)
  return()
endif()
hjtab_add_test(test_pipeline SOURCES pipeline_test.cpp LIBS hjtab::pipeline nlohmann_json::nlohmann_json)
