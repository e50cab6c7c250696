#pragma once
// CIE 1931 colours as MGF gives them (chromaticities, spectra, black bodies, mixtures) and their
// conversion to the solver's linear RGB.
//
// The RGB is MGF's own recommendation (its notes on RGB and CIE colours): the nominal CRT
// primaries R (0.640, 0.330), G (0.290, 0.600), B (0.150, 0.060) with the equal-energy white
// point E (1/3, 1/3), so that MGF's neutral grey is r = g = b and a photometric quantity (rd, ed)
// is the luminance Y of the RGB triple.

#include <span>

#include "solver/rgb.h"
#include "solver/vec3.h"

namespace hrad {

// A colour as CIE XYZ in any scale: only its chromaticity matters, as in MGF. Y = 0 (cxy with
// y = 0, which MGF files contain) is a colour without luminance that nothing can be made of.
struct CieColor {
  double X = 1, Y = 1, Z = 1;  // equal-energy grey
};

// From (x, y) chromaticity.
CieColor from_chromaticity(double x, double y);
// A relative spectrum sampled evenly from l_min to l_max nanometres (zero outside).
CieColor from_spectrum(double l_min, double l_max, std::span<const double> samples);
// A black body at the given temperature in kelvin.
CieColor from_black_body(double kelvin);
// Weights are each colour's share of the luminance, as MGF's cmix defines them; each colour
// needs Y > 0.
CieColor mix(std::span<const double> weights, std::span<const CieColor> colors);

double chromaticity_x(const CieColor& c);
double chromaticity_y(const CieColor& c);

// Linear RGB whose luminance Y is `photometric` (a reflectance, or an emittance in any unit);
// needs Y > 0.
// Channels may leave [0, 1) for saturated colours; the caller decides what to do with them.
Rgb to_rgb(const CieColor& c, double photometric);
// The luminance of an RGB triple under the same primaries.
double photometric(const Rgb& c);

}  // namespace hrad
