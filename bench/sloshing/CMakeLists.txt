# make accuracy: the sloshing validation case over mesh sizes and time steps.
add_executable(uk-accuracy-sloshing accuracy.c)
target_link_libraries(uk-accuracy-sloshing PRIVATE ukverify ukpost ukmesher ukiyane)
