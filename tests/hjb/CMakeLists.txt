hjtab_add_test(test_hjb_levelset SOURCES levelset_analytic_test.cpp levelset_air3d_test.cpp
  levelset_dubins_test.cpp levelset_spec_test.cpp LIBS hjtab::hjb)
