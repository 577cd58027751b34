hils_add_test(plant_test LIBS sim)
hils_add_test(scenario_test LIBS sim)
hils_add_test(scene_test LIBS sim)
