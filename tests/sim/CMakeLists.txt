if(TARGET hjtab::sim)
  hjtab_add_test(test_sim SOURCES plant_test.cpp scenario_test.cpp auv3dof_plant_test.cpp
    LIBS hjtab::sim)
  # Closed loops on solved tables: each case solves (or reuses) a small table, a few seconds.
  hjtab_add_test(test_sim_closed_loop SOURCES closed_loop_test.cpp LIBS hjtab::sim)
endif()
