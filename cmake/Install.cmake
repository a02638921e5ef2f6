# `cmake --install BUILD [--prefix PREFIX]`: the fingerbench binary in PREFIX/bin, its data in
# PREFIX/share/fingerbench (found by the binary relative to itself, bench/cli/data_dir.hpp) with
# the layout FINGERBENCH_DATA_DIR expects, and the bash completion.
include(GNUInstallDirs)
set(FB_DATA ${CMAKE_INSTALL_DATADIR}/fingerbench)
install(TARGETS fingerbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scenarios/ DESTINATION ${FB_DATA}/scenarios FILES_MATCHING PATTERN "*.yaml"
        PATTERN "*.md")
install(DIRECTORY objects/data/ DESTINATION ${FB_DATA}/objects FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY thresholds/ DESTINATION ${FB_DATA}/thresholds FILES_MATCHING PATTERN "*.yaml"
        PATTERN "*.md")
install(DIRECTORY sweeps/ DESTINATION ${FB_DATA}/sweeps FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY results/plots/ DESTINATION ${FB_DATA}/results/plots FILES_MATCHING PATTERN "*.py")
install(DIRECTORY results/report/ DESTINATION ${FB_DATA}/results/report
        FILES_MATCHING PATTERN "*.py" PATTERN "*.js" PATTERN "*.css")
install(DIRECTORY results/viewer/ DESTINATION ${FB_DATA}/results/viewer
        FILES_MATCHING PATTERN "*.html" PATTERN "*.js")
install(FILES bench/cli/fingerbench-completion.bash
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME fingerbench)
