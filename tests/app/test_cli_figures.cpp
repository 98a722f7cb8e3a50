// Figures as PDF and SVG from the command line: `ovallab figure --out F.pdf|F.svg` and a run's
// [output] figure_formats; their text read back by Debian's tools (poppler's pdftotext, python3's
// XML parser); another extension refused with exit 1, writing nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../common/test_files.h"
#include "run_binary.h"

namespace {

namespace fs = std::filesystem;
using namespace ovallab::test;

bool has_renderer() { return capture(bin() + " --version").text.find("renderer OSMesa") != std::string::npos; }
bool has_program(const std::string& name) { return capture("command -v " + name).code == 0; }

// the tiny scene run with its figures in the three formats
const fs::path& tiny_run() {
  static const fs::path d = [] {
    const fs::path r = scratch("figures_run");
    const Output o = capture(bin() + " run " + tiny() + " --out " + r.string() + " --no-frames --quiet --set " +
                             sq("output.figure_formats=[\"png\", \"pdf\", \"svg\"]"));
    EXPECT_EQ(o.code, 0) << o.text;
    return r;
  }();
  return d;
}

TEST(CliFigures, ARunWritesItsFiguresInEachFormatItAsks) {
  if (!has_renderer()) GTEST_SKIP() << "built without the renderer (-DOVALLAB_RENDER=OFF): no figures";
  for (const char* stem : {"figs2-5", "fig2_qp_eps1", "fig5_Z_eps1", "stage1_compression", "energy", "roses", "fabric"})
    for (const char* ext : {".png", ".pdf", ".svg"}) {
      const fs::path f = tiny_run() / "figures" / (std::string(stem) + ext);
      EXPECT_TRUE(fs::exists(f) && fs::file_size(f) > 1000) << f;
    }
  // only the formats asked for
  const fs::path d = scratch("figures_pdf_only");
  const Output o = capture(bin() + " run " + tiny() + " --out " + d.string() + " --no-frames --quiet --set " +
                           sq("output.figure_formats=[\"pdf\"]"));
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_TRUE(fs::exists(d / "figures/figs2-5.pdf"));
  for (const auto& e : fs::directory_iterator(d / "figures")) EXPECT_EQ(e.path().extension(), ".pdf") << e.path();
}

TEST(CliFigures, PdfTextIsText) {
  if (!has_renderer()) GTEST_SKIP() << "built without the renderer (-DOVALLAB_RENDER=OFF): no figures";
  if (!has_program("pdftotext")) GTEST_SKIP() << "no pdftotext: apt-get install poppler-utils (bash tools/install-deps.sh --test)";
  const fs::path d = scratch_dir("figures", "pdf");
  const Output o = capture(bin() + " figure " + tiny_run().string() + " --out " + (d / "f.pdf").string());
  ASSERT_EQ(o.code, 0) << o.text;
  const Output text = capture("pdftotext " + (d / "f.pdf").string() + " -");
  ASSERT_EQ(text.code, 0) << text.text;
  for (const char* s : {"stress ratio q/p", "axial strain", "shear strain", "volumetric strain", "coordination number Z", "tiny"})
    EXPECT_NE(text.text.find(s), std::string::npos) << s << " is not in the PDF's text:\n" << text.text;
  // a stage's own chart and the roses too
  ASSERT_EQ(capture(bin() + " figure " + tiny_run().string() + " --kind stage --stage 1 --out " + (d / "s.pdf").string()).code, 0);
  EXPECT_NE(capture("pdftotext " + (d / "s.pdf").string() + " -").text.find("void ratio"), std::string::npos);
  const std::string roses = capture("pdftotext " + (tiny_run() / "figures/roses.pdf").string() + " -").text;
  EXPECT_NE(roses.find("contact normals"), std::string::npos) << roses;
}

TEST(CliFigures, SvgParsesAsXmlWithItsLabelsAsTextElements) {
  if (!has_renderer()) GTEST_SKIP() << "built without the renderer (-DOVALLAB_RENDER=OFF): no figures";
  const fs::path d = scratch_dir("figures", "svg");
  const Output o = capture(bin() + " figure " + tiny_run().string() + " --kind 2 --out " + (d / "f.svg").string());
  ASSERT_EQ(o.code, 0) << o.text;
  // Debian's python3 parses it; each <text> element's text, its tspans (sub- and superscripts) joined
  const Output texts = capture(
      "/usr/bin/python3 -c \"import sys, xml.etree.ElementTree as ET\n"
      "root = ET.parse(sys.argv[1]).getroot()\n"
      "assert root.tag == '{http://www.w3.org/2000/svg}svg', root.tag\n"
      "for t in root.iter('{http://www.w3.org/2000/svg}text'): print(''.join(t.itertext()))\" " +
      (d / "f.svg").string());
  ASSERT_EQ(texts.code, 0) << texts.text;
  for (const char* s : {"\nstress ratio q/p\n", "\naxial strain ε1 (%)\n", "\nStress ratio against axial strain\n", "\ntiny\n"})
    EXPECT_NE(("\n" + texts.text).find(s), std::string::npos) << s << " is no text element:\n" << texts.text;
}

TEST(CliFigures, AnotherExtensionIsRefusedAndNothingIsWritten) {
  const fs::path d = scratch_dir("figures", "refused");
  // refused before the run directory is read: one that does not exist is not named
  for (const std::string args : {" --out F.jpg", " --out F.PDF", " --kind rose --out F.eps", " --kind stage --out F"}) {
    std::string a = args;
    a.replace(a.find("F"), 1, (d / "f").string());
    const Output o = capture(bin() + " figure " + (d / "no_run").string() + a);
    EXPECT_EQ(o.code, 1) << a << ": " << o.text;
    EXPECT_NE(o.text.find("ovallab figure: error: --out " + (d / "f").string()), std::string::npos) << o.text;
    EXPECT_NE(o.text.find("give a file name ending in .png, .pdf or .svg"), std::string::npos) << o.text;
  }
  EXPECT_TRUE(fs::is_empty(d));
  // a bad [output] figure_formats is the scene's mistake, named before anything is written
  const fs::path run = scratch("figures_bad_formats");
  const Output o = capture(bin() + " run " + tiny() + " --out " + run.string() + " --quiet --set " +
                           sq("output.figure_formats=[\"png\", \"jpg\"]"));
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("[output] key 'figure_formats' holds \"jpg\", which is not one of \"png\", \"pdf\", \"svg\""),
            std::string::npos)
      << o.text;
  EXPECT_FALSE(fs::exists(run));
}

}  // namespace
