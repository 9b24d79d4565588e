# lanemap::cuda: the ridge detector on a CUDA GPU, built when nvcc is found (LANEMAP_CUDA=ON, the
# default). The per-pixel math is the CPU's (localizer/include/lanemap/localizer/ridge_impl.hpp).
if(NOT LANEMAP_HAVE_CUDA)
  return()
endif()
add_library(lanemap_cuda src/ridge_cuda.cu)
add_library(lanemap::cuda ALIAS lanemap_cuda)
target_include_directories(lanemap_cuda PUBLIC include ${PROJECT_SOURCE_DIR}/localizer/include)
set_target_properties(lanemap_cuda PROPERTIES CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON POSITION_INDEPENDENT_CODE ON)
# No fused multiply-add and IEEE division/sqrt: the GPU then computes the CPU's floats bit for bit.
target_compile_options(lanemap_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false -prec-div=true -prec-sqrt=true>)
find_package(CUDAToolkit REQUIRED)
target_link_libraries(lanemap_cuda PUBLIC CUDA::cudart_static)
