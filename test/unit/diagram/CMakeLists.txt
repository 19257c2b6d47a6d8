find_package(pugixml REQUIRED)
actionpool_test_folder(diagram LIBS actionpool::diagram pugixml::pugixml)
