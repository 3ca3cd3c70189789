// SPDX-License-Identifier: GPL-3.0-or-later
// XDMF 3 text of the results file's snapshots, written atomically beside the HDF5 file.
#include "engine/output/xdmf_index.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace gouge::xdmf {

namespace {

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string format_double(double value) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.17g", value);
  return buffer.data();
}

std::string hdf_item(const std::string& h5_name, const std::string& dataset,
                     const std::string& dims, const char* number_type, int precision) {
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + number_type +
         "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" +
         xml_escape(h5_name) + ":" + dataset + "</DataItem>";
}

}  // namespace

std::string text(const std::string& h5_name, std::size_t nodes, std::size_t elements,
                 const std::vector<Snapshot>& snapshots) {
  const std::string n = std::to_string(nodes);
  const std::string e = std::to_string(elements);
  auto item = [&](const std::string& dataset, const std::string& dims, const char* number_type,
                  int precision) { return hdf_item(h5_name, dataset, dims, number_type, precision); };
  std::string x;
  x += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  x += "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n";
  x += "<Domain>\n";
  x += "<Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Snapshot& s : snapshots) {
    const std::string base = "/snapshots/" + s.name;
    x += "<Grid Name=\"" + s.name + "\" GridType=\"Uniform\">\n";
    x += "<Time Value=\"" + format_double(s.time) + "\"/>\n";
    x += "<Topology TopologyType=\"Triangle\" NumberOfElements=\"" + e + "\">" +
         item("/mesh/triangles", e + " 3", "Int", 4) + "</Topology>\n";
    x += "<Geometry GeometryType=\"XY\">" + item(base + "/position", n + " 2", "Float", 8) +
         "</Geometry>\n";
    x += "<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">" +
         item(base + "/velocity", n + " 2", "Float", 8) + "</Attribute>\n";
    x += "<Attribute Name=\"stress\" AttributeType=\"Matrix\" Center=\"Cell\">" +
         item(base + "/stress", e + " 3", "Float", 8) + "</Attribute>\n";
    x += "<Attribute Name=\"element_body\" AttributeType=\"Scalar\" Center=\"Cell\">" +
         item("/mesh/element_body", e, "Int", 4) + "</Attribute>\n";
    x += "</Grid>\n";
  }
  x += "</Grid>\n</Domain>\n</Xdmf>\n";
  return x;
}

void write(const std::string& xdmf_path, const std::string& h5_name, std::size_t nodes,
           std::size_t elements, const std::vector<Snapshot>& snapshots) {
  const std::string temporary = xdmf_path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text(h5_name, nodes, elements, snapshots);
    out.close();
    if (!out) throw std::runtime_error("cannot write XDMF index '" + temporary + "'");
  }
  std::error_code error;
  std::filesystem::rename(temporary, xdmf_path, error);
  if (error) {
    throw std::runtime_error("cannot rename '" + temporary + "' to '" + xdmf_path +
                             "': " + error.message());
  }
}

}  // namespace gouge::xdmf
