if(TARGET hjtab::sim)
  hjtab_add_test(test_sim SOURCES plant_test.cpp scenario_test.cpp auv3dof_plant_test.cpp
    LIBS hjtab::sim)
  # Closed loops on solved tables: each case solves (or reuses) a small table, a few seconds.
  hjtab_add_test(test_sim_closed_loop SOURCES closed_loop_test.cpp LIBS hjtab::sim)
  # Tables that do not fit their scenario: small solves (9 x 9 x 8) and hand-written files.
  hjtab_add_test(test_sim_table_check SOURCES table_check_test.cpp
    LIBS hjtab::sim hjtab::formats hjtab::hjb)
endif()
if(TARGET hjtab::sim)
  # A current switching mid-mission (4 small situations solved once) and the new keys' refusals.
  hjtab_add_test(test_sim_current SOURCES current_test.cpp LIBS hjtab::sim)
endif()
if(TARGET hjtab::sim)
  # RAS-MPC sub-steps in the closed loop: one small still-water table, four short flights.
  hjtab_add_test(test_sim_ras SOURCES ras_test.cpp LIBS hjtab::sim)
endif()
if(TARGET hjtab::sim)
  # One strict field reader: bad scenarios by table, and one message shape for SL specs,
  # level-set specs and scenarios (parsing only, no solve).
  hjtab_add_test(test_sim_field_reader SOURCES field_reader_test.cpp LIBS hjtab::sim hjtab::hjb)
  # A 6-D auv3dof table flown directly (thrust and moment, no inner loop): one small solve, 3 seeds.
  hjtab_add_test(test_sim_direct_auv3dof SOURCES direct_auv3dof_test.cpp LIBS hjtab::sim)
endif()
