find_package(OpenCV REQUIRED COMPONENTS core imgproc)
amr_add_app(amr-slam SOURCES main.cpp DEPS amr::slam amr::eval amr::io amr::maps amr::core opencv_core opencv_imgproc)
