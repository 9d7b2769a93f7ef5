# Every dependency is a Debian package; scripts/install-deps.sh installs them.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(Threads REQUIRED)
find_package(doctest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(pugixml REQUIRED)
# PCL's config is slow and noisy; the components are the ones the project uses.
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters features keypoints kdtree search
             segmentation sample_consensus registration recognition surface)
find_package(nlohmann_json REQUIRED)
