// rockcut: the XDMF sidecar of results.h5, for ParaView: per frame a spatial collection of
// the discs (points with radius, speed, fragment_id), the cracks logged by then (line
// cells with their type, 0 tensile and 1 shear) and the walls (line cells with their group).
#include <sstream>

#include "io/results_h5.hpp"
#include "io/results_layout.hpp"

namespace rockcut {
namespace {

using results_layout::kRock;

// An HDF dataset as an XDMF data item.
std::string hdf_item(const std::string& h5, const std::string& ds, const std::string& dims,
                     const char* type, int prec) {
  std::ostringstream s;
  s << "      <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\""
    << prec << "\" Format=\"HDF\">" << h5 << ":" << ds << "</DataItem>\n";
  return s.str();
}

// A hyperslab of rows [start, start + count) of a dataset of `all` rows (and `comps`
// columns, 0 for a one-dimensional dataset).
std::string row_slab(const std::string& h5, const std::string& ds, size_t start, size_t count,
                     size_t all, int comps, const char* type, int prec) {
  std::ostringstream s;
  const std::string c = comps > 0 ? " " + std::to_string(comps) : "";
  s << "     <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << count << c
    << "\" Type=\"HyperSlab\">\n"
    << "      <DataItem Dimensions=\"3 " << (comps > 0 ? 2 : 1) << "\" Format=\"XML\">" << start
    << (comps > 0 ? " 0" : "") << " 1" << (comps > 0 ? " 1" : "") << " " << count << c
    << "</DataItem>\n"
    << hdf_item(h5, ds, std::to_string(all) + c, type, prec) << "     </DataItem>\n";
  return s.str();
}

// Frame k of a [frames][n](...) series.
std::string frame_slab(const std::string& h5, const std::string& ds, int64_t k, int64_t frames,
                       size_t n, int comps, const char* type, int prec) {
  std::ostringstream s;
  const std::string fd = comps > 1 ? " " + std::to_string(comps) : "";
  const std::string start = comps > 1 ? " 0" : "", stride = comps > 1 ? " 1" : "";
  s << "     <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << n << fd
    << "\" Type=\"HyperSlab\">\n"
    << "      <DataItem Dimensions=\"3 " << (comps > 1 ? 3 : 2) << "\" Format=\"XML\">" << k << " 0"
    << start << " 1 1" << stride << " 1 " << n << fd << "</DataItem>\n"
    << hdf_item(h5, ds, std::to_string(frames) + " " + std::to_string(n) + fd, type, prec)
    << "     </DataItem>\n";
  return s.str();
}

}  // namespace

std::string ResultsWriter::xdmf_text() const {
  const std::string h5 = path_.substr(path_.rfind('/') + 1);
  const size_t cracks = cracks_written_;
  const OutlineShape& wo = outline_;
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<Xdmf Version=\"2.0\">\n <Domain>\n"
    << "  <Grid Name=\"results\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (int64_t k = 0; k < frames_; ++k) {
    o << "  <Grid Name=\"frame" << k << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
      << "   <Time Value=\"" << times_[k] << "\"/>\n"
      << "   <Grid Name=\"rock\" GridType=\"Uniform\">\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n_
      << "\" NodesPerElement=\"1\"/>\n"
      << "    <Geometry GeometryType=\"XY\">\n"
      << frame_slab(h5, kRock + "/position/value", k, frames_, n_, 2, "Float", 8)
      << "    </Geometry>\n"
      << "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << hdf_item(h5, kRock + "/radius", std::to_string(n_), "Float", 8) << "    </Attribute>\n"
      << "    <Attribute Name=\"fragment_id\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << frame_slab(h5, kRock + "/fragment_id/value", k, frames_, n_, 1, "Int", 4)
      << "    </Attribute>\n"
      << "    <Attribute Name=\"speed\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << frame_slab(h5, kRock + "/speed/value", k, frames_, n_, 1, "Float", 8)
      << "    </Attribute>\n   </Grid>\n";
    // A frame before the first crack has no crack grid (an empty one upsets readers).
    const size_t mk = size_t(k) < frame_cracks_.size() ? frame_cracks_[k] : 0;
    if (mk > 0)
      o << "   <Grid Name=\"cracks\" GridType=\"Uniform\">\n"
        << "    <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << mk
        << "\" NodesPerElement=\"2\">\n"
        << row_slab(h5, "/lines/cracks/connectivity", 0, mk, cracks, 2, "Int", 8)
        << "    </Topology>\n"
        << "    <Geometry GeometryType=\"XY\">\n"
        << hdf_item(h5, "/lines/cracks/nodes", std::to_string(2 * cracks) + " 2", "Float", 8)
        << "    </Geometry>\n"
        << "    <Attribute Name=\"crack_type\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << row_slab(h5, "/cracks/type", 0, mk, cracks, 0, "Int", 8) << "    </Attribute>\n"
        << "    <Attribute Name=\"crack_step\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << row_slab(h5, "/cracks/step", 0, mk, cracks, 0, "Int", 8) << "    </Attribute>\n"
        << "   </Grid>\n";
    if (wo.cells > 0)
      o << "   <Grid Name=\"walls\" GridType=\"Uniform\">\n"
        << "    <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << wo.cells
        << "\" NodesPerElement=\"2\">\n"
        // A slab, not the plain dataset: ParaView 5.11 then does not try to cache the
        // geometry of a fixed topology (and logs an error it cannot).
        << row_slab(h5, "/lines/walls/connectivity", 0, wo.cells, wo.cells, 2, "Int", 8)
        << "    </Topology>\n"
        << "    <Geometry GeometryType=\"XY\">\n"
        << frame_slab(h5, "/lines/walls/nodes", k, frames_, wo.nodes, 2, "Float", 8)
        << "    </Geometry>\n"
        << "    <Attribute Name=\"wall_group\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << hdf_item(h5, "/lines/walls/group", std::to_string(wo.cells), "Int", 4)
        << "    </Attribute>\n   </Grid>\n";
    o << "  </Grid>\n";
  }
  o << "  </Grid>\n </Domain>\n</Xdmf>\n";
  return o.str();
}

}  // namespace rockcut
