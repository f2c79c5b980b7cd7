# Tests of the ride model and its analyses, in the layout of sim/.
add_subdirectory(model)
add_subdirectory(modal)
add_subdirectory(doe)
