// libFuzzer target: the reference library's XML model format (Model::load_xml).
#include "fuzz_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  fuzz_model_file(data, size, alm::lwpr::Model::Format::xml);
  return 0;
}
