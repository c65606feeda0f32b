cmake_minimum_required(VERSION 3.10)
project(hexa_description)

# Data only: the airframe YAMLs. Consumers call find_package(hexa_description) (or list it in
# their catkin COMPONENTS) and read ${hexa_description_CONFIG_DIR}/<airframe>.yaml.
find_package(catkin REQUIRED)
catkin_package(CFG_EXTRAS ${PROJECT_NAME}-extras.cmake)

install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
