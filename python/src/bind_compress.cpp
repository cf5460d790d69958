// hjtab.compress: error-bounded compression of a Table or TableSet with the codecs of
// `hjtab compress`, every node verified; returns the decoded table and the measured error.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "hjtab/error.hpp"

namespace hjtab::python {

namespace {

py::tuple compress_obj(py::handle obj, double tol, const std::string& codec_name, bool relative,
                       const std::vector<std::uint32_t>& tile, std::uint32_t block,
                       const std::string& layout_name) {
  const Target t = target_of(obj, "compress");
  const compress::Codec codec = compress::parse_codec(codec_name);
  using Layout = compress::EncodeOptions::Layout;
  Layout layout = Layout::kAuto;
  if (layout_name == "plain")
    layout = Layout::kPlain;
  else if (layout_name == "layered")
    layout = Layout::kLayered;
  else if (layout_name != "auto")
    throw Error(ErrorCode::kInvalidArgument,
                "layout must be auto, plain or layered (got '" + layout_name + "')");
  if (codec != compress::Codec::kLossless && !(tol > 0))
    throw Error(ErrorCode::kInvalidArgument, "tol must be > 0 (got " + std::to_string(tol) + ")");
  if (!std::isfinite(tol))
    throw Error(ErrorCode::kInvalidArgument,
                "tol must be finite (got " + std::to_string(tol) + ")");
  const Store& src = *t.store;
  const std::size_t one = t.situation;
  auto out = store_of(src.materialize(one), src.source);
  out->read_only = true;  // the values are what the payload decodes to
  double worst = 0.0;
  {
    py::gil_scoped_release release;
    const Grid& g = out->set.grid();
    for (std::size_t k = 0; k < out->size(); ++k) {
      std::vector<double>& v = out->set.table(k).values;
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      compress::EncodeOptions o;
      o.codec = codec;
      o.tolerance = relative ? tol * (*hi - *lo) : tol;
      o.tile_shape = tile;  // empty: the codec's own shape, as `hjtab compress` without --tile
      o.block = block;
      o.tiled_layout = layout;
      if (codec != compress::Codec::kLossless && !(o.tolerance > 0))
        throw Error(
            ErrorCode::kInvalidArgument,
            "situation " + std::to_string(k) + ": constant values make the relative tolerance 0");
      compress::Encoded e = compress::encode(g, v, o);
      v = compress::decode(g, e.codec_id, e.payload);
      worst = std::max(worst, e.max_error);
      out->encoded[k] = std::move(e);
    }
  }
  py::object result =
      one == static_cast<std::size_t>(-1) ? py::cast(PySet{out}) : py::cast(PyTable{out, 0});
  return py::make_tuple(result, worst);
}

}  // namespace

void register_compress(py::module_& m) {
  m.def(
      "compress", &compress_obj, py::arg("table"), py::arg("tol"), py::arg("codec") = "auto",
      py::arg("relative") = false, py::kw_only(), py::arg("tile") = std::vector<std::uint32_t>{}, py::arg("block") = 4,
      py::arg("layout") = "auto",
      "Compresses a Table or TableSet so that max |V - V'| <= tol at every node (tol a fraction "
      "of\n"
      "each situation's value range with relative=True); codec auto|tiled|blockq|zfp|tt|lossless.\n"
      "Returns (compressed, max_error): the decoded, read-only table(s), which hjtab.save writes "
      "to\n"
      ".hjt with the verified payload, and the largest error measured over every node.\n"
      "tile: TILED edges, [] for the codec's default shape, [e] for all axes or one per axis.\n"
      "layout: TILED layered (coarse layer + bricks), plain (independent tiles) or auto.");
  m.def("codecs", [] { return compress::codec_names(); });  // the encoder's codec table
}

}  // namespace hjtab::python
