mu_add_test_areas()
