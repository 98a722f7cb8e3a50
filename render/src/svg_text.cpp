#include "svg_text.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <cstdio>
#include <stdexcept>

namespace ovallab::render::detail {
namespace {

const xmlChar* xml(const char* s) { return reinterpret_cast<const xmlChar*>(s); }

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);  // a hundredth of a pixel
  return buf;
}

void attribute(xmlNodePtr node, const char* name, const std::string& value) {
  xmlNewProp(node, xml(name), xml(value.c_str()));
}

std::string hex(const Rgba& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

}  // namespace

void add_svg_text(const std::string& path, const std::vector<TextLayout>& texts, double pt_per_px, double em_per_px) {
  xmlDocPtr doc = xmlReadFile(path.c_str(), nullptr, XML_PARSE_NONET | XML_PARSE_HUGE | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
  if (doc == nullptr) throw std::runtime_error("renderer: cairo's SVG " + path + " does not parse as XML");
  xmlNodePtr root = xmlDocGetRootElement(doc);
  xmlNsPtr svg = root->ns;
  // one group over the drawing, in the drawing's px: the text is over every shape (the layouts
  // put their text on free ground, so this shows only where a legend's card would hide a label)
  xmlNodePtr group = xmlNewChild(root, svg, xml("g"), nullptr);
  attribute(group, "transform", "scale(" + number(pt_per_px) + ")");
  attribute(group, "font-family", "DejaVu Sans, sans-serif");
  xmlNodeSetSpacePreserve(group, 1);  // the labels' spaces as written
  for (const TextLayout& t : texts) {
    xmlNodePtr text = xmlNewChild(group, svg, xml("text"), nullptr);
    // anchored as laid out, so that a viewer without DejaVu Sans still centres and right-aligns
    attribute(text, "x", number(t.x));
    attribute(text, "y", number(t.y + t.baseline));
    if (t.h != Align::Start) attribute(text, "text-anchor", t.h == Align::Centre ? "middle" : "end");
    attribute(text, "font-size", number(em_per_px * t.size_px));
    attribute(text, "fill", hex(t.colour));
    if (t.colour[3] < 255) attribute(text, "fill-opacity", number(t.colour[3] / 255.0));
    if (t.vertical) attribute(text, "transform", "rotate(-90 " + number(t.x) + " " + number(t.y) + ")");
    // sub- and superscripts as tspans lifted by dy (which shifts what follows: the next run
    // shifts back)
    float baseline = t.baseline;
    for (const TextRun& r : t.runs) {
      if (r.text.empty()) continue;
      const std::string s = clean_utf8(r.text);
      if (r.size_px == t.size_px && r.baseline == baseline) {
        xmlNodeAddContent(text, xml(s.c_str()));
        continue;
      }
      xmlNodePtr span = xmlNewTextChild(text, svg, xml("tspan"), xml(s.c_str()));
      if (r.baseline != baseline) attribute(span, "dy", number(r.baseline - baseline));
      if (r.size_px != t.size_px) attribute(span, "font-size", number(em_per_px * r.size_px));
      baseline = r.baseline;
    }
  }
  const int written = xmlSaveFileEnc(path.c_str(), doc, "UTF-8");
  xmlFreeDoc(doc);
  if (written < 0) throw std::runtime_error("renderer: cannot write " + path + " (disk full?)");
}

}  // namespace ovallab::render::detail
