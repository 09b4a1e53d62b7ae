#include "models/vogue/rtl_models/types.h"

namespace vrw::rtl::vogue {

std::ostream& operator<<(std::ostream& os, const SampleTag& t) {
  return os << "ray " << t.ray << " k " << t.k << (t.last ? " last" : "");
}
std::ostream& operator<<(std::ostream& os, const AccessReq& r) { return os << r.tag << " access " << r.access; }
std::ostream& operator<<(std::ostream& os, const Octet& o) { return os << o.tag << " access " << o.access; }
std::ostream& operator<<(std::ostream& os, const RexSample& s) {
  return os << s.tag << " S " << s.S << " |G| " << s.mag;
}
std::ostream& operator<<(std::ostream& os, const ShadedSample& s) {
  return os << s.r << " alpha " << s.alpha << " c " << s.c[0] << "," << s.c[1] << "," << s.c[2];
}
std::ostream& operator<<(std::ostream& os, const PixelWrite& p) {
  return os << "pixel " << p.pixel << " " << p.rgba[0] << "," << p.rgba[1] << "," << p.rgba[2] << "," << p.rgba[3];
}

void sc_trace(sc_core::sc_trace_file* tf, const SampleTag& t, const std::string& n) {
  sc_core::sc_trace(tf, t.ray, n + ".ray");
  sc_core::sc_trace(tf, t.k, n + ".k");
  sc_core::sc_trace(tf, t.last, n + ".last");
  for (int a = 0; a < 3; ++a) sc_core::sc_trace(tf, t.P[a], n + ".P" + "xyz"[a]);
}
void sc_trace(sc_core::sc_trace_file* tf, const AccessReq& r, const std::string& n) {
  sc_trace(tf, r.tag, n + ".tag");
  sc_core::sc_trace(tf, r.access, n + ".access");
  sc_core::sc_trace(tf, r.x[0], n + ".x0");
  sc_core::sc_trace(tf, r.y[0], n + ".y0");
  sc_core::sc_trace(tf, r.z[0], n + ".z0");
}
void sc_trace(sc_core::sc_trace_file* tf, const Octet& o, const std::string& n) {
  sc_trace(tf, o.tag, n + ".tag");
  sc_core::sc_trace(tf, o.access, n + ".access");
  for (int i = 0; i < 8; ++i) sc_core::sc_trace(tf, o.v[i], n + ".v" + std::to_string(i));
}
void sc_trace(sc_core::sc_trace_file* tf, const RexSample& s, const std::string& n) {
  sc_trace(tf, s.tag, n + ".tag");
  sc_core::sc_trace(tf, s.S, n + ".S");
  for (int a = 0; a < 3; ++a) sc_core::sc_trace(tf, s.g[a], n + ".G" + "xyz"[a]);
  sc_core::sc_trace(tf, s.mag, n + ".mag");
}
void sc_trace(sc_core::sc_trace_file* tf, const ShadedSample& s, const std::string& n) {
  sc_trace(tf, s.r, n);
  sc_core::sc_trace(tf, s.vi, n + ".vi");
  sc_core::sc_trace(tf, s.alpha, n + ".alpha");
  sc_core::sc_trace(tf, s.diff, n + ".diff");
  sc_core::sc_trace(tf, s.spec, n + ".spec");
  for (int q = 0; q < 3; ++q) sc_core::sc_trace(tf, s.c[q], n + ".c" + "rgb"[q]);
}
void sc_trace(sc_core::sc_trace_file* tf, const PixelWrite& p, const std::string& n) {
  sc_core::sc_trace(tf, p.pixel, n + ".pixel");
  for (int q = 0; q < 4; ++q) sc_core::sc_trace(tf, p.rgba[q], n + "." + "RGBA"[q]);
}

}  // namespace vrw::rtl::vogue
