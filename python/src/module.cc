// The Python module `vsrrt` (python/vsrrt/_vsrrt): the stages, the simulator and the mission on numpy
// arrays. See docs/PYTHON.md; the stub python/vsrrt/__init__.pyi lists every name.
#include <spdlog/spdlog.h>

#include "python/src/conversions.h"
#include "vsrrt/common/file_io.h"

PYBIND11_MODULE(_vsrrt, m) {
  namespace py = pybind11;
  using namespace vsrrt::python;
  m.doc() = "vsrrt: perception -> RRT planning -> visual servoing of a robot arm, simulated in MuJoCo.";
  // Bad input and misuse: vsrrt::Error, raised as vsrrt.Error (a ValueError) with the C++ message.
  py::register_exception<vsrrt::Error>(m, "Error", PyExc_ValueError).attr("__doc__") =
      "Bad input or misuse: the message names the file, field or value (the C++ vsrrt::Error).";
  // As the command-line tool: the libraries' logs only from warnings up (they never print results).
  spdlog::set_level(spdlog::level::warn);
  m.attr("data_dir") = vsrrt::DataDir();
  m.def(
      "read_image",
      [](const std::string& path, bool grey) {
        vsrrt::ImageU8 image;
        {
          py::gil_scoped_release release;
          image = vsrrt::ReadImage(path, grey);
        }
        return ImageArray(std::move(image));
      },
      py::arg("path"), py::arg("grey") = false, "Reads a PNG or JPEG: uint8 (H, W, 3) RGB, or (H, W) with grey=True.");
  m.def(
      "write_png",
      [](const std::string& path, py::handle image) {
        const ImageView view = ToImageView(image, "image");
        vsrrt::ImageU8 copy(view.width, view.height, view.channels);
        std::copy(view.data(), view.data() + copy.data.size(), copy.data.begin());
        py::gil_scoped_release release;
        vsrrt::WritePng(path, copy);
      },
      py::arg("path"), py::arg("image"), "Writes a uint8 (H, W) or (H, W, 3) image as PNG (whole or not at all).");
  BindPerception(m);
  BindRobot(m);
  BindPlanning(m);
  BindServo(m);
  BindSimulation(m);
}
