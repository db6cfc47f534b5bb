mu_add_gtest(tyre_tests
  SOURCES road_model_test.cpp magic_formula_test.cpp normalisation_test.cpp shape_ambiguity_test.cpp
          float_math_test.cpp
  LIBS mu_estimator)
