//! Test helpers: is a figure more than its frame? A figure whose data went missing still has a
//! title, axes, ticks and a grid, so "the files exist and are not empty" proves nothing; what
//! proves something is colour inside the plotting areas (the theme draws frames, grids and text
//! in black and greys, data in the palette's colours) and coloured shapes in the SVG.

use std::ops::Range;
use std::path::PathBuf;

use plotters::prelude::*;

use crate::plot::{self, Drawing, PlotArea};
use crate::theme;

/// A fresh, empty folder for one test's files.
pub(crate) fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ftc-figures-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// What a figure became: its SVG text, and the RGB pixels of the PNG as drawn (by the same
/// code that wrote the file) with the plotting areas it reported.
pub(crate) struct Drawn {
    pub(crate) svg: String,
    size: (u32, u32),
    pixels: Vec<u8>,
    pub(crate) areas: Vec<PlotArea>,
}

/// Writes `drawing` as `name.svg` and `name.png` through [`plot::write()`], checks the PNG file's
/// header (a PNG of the figure's size), and draws the raster once more into memory to look at.
pub(crate) fn draw(drawing: &impl Drawing, name: &str) -> Drawn {
    theme::ensure_font().expect("font");
    let dir = temp_dir(name);
    let [svg, png] = plot::write(drawing, &dir, name).expect("written");
    let svg = std::fs::read_to_string(svg).expect("svg");
    let png = std::fs::read(png).expect("png");
    let size = drawing.size();
    assert_eq!(png.get(..8), Some(&b"\x89PNG\r\n\x1a\n"[..]), "{name}.png is no PNG");
    let be = |at: usize| u32::from_be_bytes(png[at..at + 4].try_into().expect("4 bytes"));
    assert_eq!((be(16), be(20)), size, "{name}.png has the wrong size");
    let mut pixels = vec![0u8; size.0 as usize * size.1 as usize * 3];
    let areas = {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        plot::paint(drawing, &root, true).expect("drawn")
    };
    let _ = std::fs::remove_dir_all(&dir);
    Drawn { svg, size, pixels, areas }
}

/// Coloured, as opposed to black, white or grey: what the palette gives data and nothing else.
fn coloured(rgb: [u8; 3]) -> bool {
    let (hi, lo) = (rgb.iter().max().copied().unwrap_or(0), rgb.iter().min().copied().unwrap_or(0));
    hi - lo >= 60
}

impl Drawn {
    /// The share of coloured pixels in the rectangle.
    pub(crate) fn ink(&self, (xs, ys): &(Range<i32>, Range<i32>)) -> f64 {
        let (w, h) = (self.size.0 as i32, self.size.1 as i32);
        let (xs, ys) = (xs.start.max(0)..xs.end.min(w), ys.start.max(0)..ys.end.min(h));
        let (mut ink, mut all) = (0usize, 0usize);
        for y in ys {
            for x in xs.clone() {
                let i = 3 * (y * w + x) as usize;
                all += 1;
                ink += usize::from(coloured([self.pixels[i], self.pixels[i + 1], self.pixels[i + 2]]));
            }
        }
        ink as f64 / all.max(1) as f64
    }

    /// The number of data shapes in the SVG: polylines of ten points or more (no dash, tick or
    /// legend swatch has as many), circles, rectangles and polygons, stroked or filled in a
    /// colour.
    pub(crate) fn coloured_shapes(&self) -> usize {
        let long_line = |l: &str| l.starts_with("<polyline") && l.split("points=\"").nth(1).is_some_and(|p| p.split_whitespace().count() >= 10);
        let mark = |l: &str| ["<circle", "<rect", "<polygon"].iter().any(|s| l.starts_with(s));
        let hex = |l: &str, attr: &str| {
            let at = l.find(&format!("{attr}=\"#"))? + attr.len() + 3;
            let h = l.get(at..at + 6)?;
            let c = |k: usize| u8::from_str_radix(&h[k..k + 2], 16).ok();
            Some([c(0)?, c(2)?, c(4)?])
        };
        let is_coloured = |l: &str| hex(l, "stroke").or(hex(l, "fill")).is_some_and(coloured);
        self.svg.lines().filter(|l| (long_line(l) || mark(l)) && is_coloured(l)).count()
    }

    /// Asserts that every plotting area holds at least `min_ink` coloured pixels (as a share of
    /// its area), that there are `areas` of them, that the SVG has at least `min_shapes`
    /// coloured shapes, and that each of `texts` is set in the SVG.
    pub(crate) fn assert_drawn(&self, name: &str, areas: usize, min_ink: f64, min_shapes: usize, texts: &[&str]) {
        assert_eq!(self.areas.len(), areas, "{name}: plotting areas");
        for (k, area) in self.areas.iter().enumerate() {
            let ink = self.ink(area);
            assert!(ink >= min_ink, "{name}: plotting area {k} is {:.3} % coloured, less than {:.3} %", 100.0 * ink, 100.0 * min_ink);
        }
        let shapes = self.coloured_shapes();
        assert!(shapes >= min_shapes, "{name}: {shapes} coloured SVG shapes, fewer than {min_shapes}");
        let lines: Vec<&str> = self.svg.lines().collect();
        let set: Vec<&str> = lines.windows(2).filter(|w| w[0].starts_with("<text")).map(|w| w[1]).collect();
        for t in texts {
            assert!(set.iter().any(|s| s.contains(t)), "{name}: no text \"{t}\" in the SVG");
        }
    }
}
