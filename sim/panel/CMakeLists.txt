# The simulated SPI panel: decodes the DBI byte stream into a GRAM of the
# controller's size, behind the same link interface as spidev.
add_library(scanshade_panel_sim src/panel_sim.cpp)
target_include_directories(scanshade_panel_sim PUBLIC include)
target_link_libraries(scanshade_panel_sim PUBLIC scanshade_hal PRIVATE scanshade_png scanshade_warnings)
