# The analysis: tests that drive `sand analyse` and `sand growth` (shell scripts) on fake sweeps
# and on the committed results.
set(_analysis_dir ${CMAKE_CURRENT_SOURCE_DIR}/analysis)
add_test(NAME analysis.plots
         COMMAND bash ${_analysis_dir}/plots.sh $<TARGET_FILE:sand> ${PROJECT_SOURCE_DIR})
set_tests_properties(analysis.plots PROPERTIES LABELS "analysis" TIMEOUT 120)

add_test(NAME analysis.reproduction_plots
         COMMAND bash ${_analysis_dir}/reproduction_plots.sh $<TARGET_FILE:sand> ${PROJECT_SOURCE_DIR})
set_tests_properties(analysis.reproduction_plots PROPERTIES LABELS "analysis" TIMEOUT 180)

add_test(NAME analysis.shipped_recipe_n1000
         COMMAND bash ${_analysis_dir}/shipped_recipe.sh $<TARGET_FILE:sand> ${PROJECT_SOURCE_DIR})
set_tests_properties(analysis.shipped_recipe_n1000 PROPERTIES LABELS "analysis" TIMEOUT 120)
# The second reproduction (issue 22): the paper's classes, 1296 + 144 collisions.
add_test(NAME analysis.shipped_recipe_classes
         COMMAND bash ${_analysis_dir}/shipped_recipe.sh $<TARGET_FILE:sand> ${PROJECT_SOURCE_DIR} classes
                 seed-global-classes.share-0-of-2,seed-global-classes.share-1-of-2 seed-local-classes 1296)
set_tests_properties(analysis.shipped_recipe_classes PROPERTIES LABELS "analysis" TIMEOUT 180)

# docs/ice.md's thresholds and curves are what scripts/growth makes from the committed results.
add_test(NAME analysis.growth_docs
         COMMAND bash ${_analysis_dir}/growth_docs.sh $<TARGET_FILE:sand> ${PROJECT_SOURCE_DIR})
set_tests_properties(analysis.growth_docs PROPERTIES LABELS "analysis" TIMEOUT 120)

# The tables over the mass ratio (issue 26): shipped = made from the committed quartz study, and
# the default recipe interpolates in them between the ratio nodes.
add_test(NAME analysis.shipped_mass_ratio
         COMMAND bash ${_analysis_dir}/shipped_mass_ratio.sh $<TARGET_FILE:sand> ${PROJECT_SOURCE_DIR})
set_tests_properties(analysis.shipped_mass_ratio PROPERTIES LABELS "analysis" TIMEOUT 120)
