//! What a technique produces: an accessibility image or a radiance image.

use ssgi_reference::ao::AoImage;
use ssgi_reference::image::png::Rgb8;
use ssgi_reference::image::{ColorImage, Image};

/// What a technique produces.
pub enum Output {
    /// Accessibility.
    Ao(AoImage),
    /// Radiance (linear RGB).
    Color(ColorImage),
}

impl Output {
    pub fn to_image(&self) -> Image {
        match self {
            Output::Ao(a) => a.to_image(),
            Output::Color(c) => c.to_image(),
        }
    }

    pub fn preview(&self) -> Rgb8 {
        match self {
            Output::Ao(a) => Rgb8::scalar(a.width, a.height, &a.coverage, &a.value),
            Output::Color(c) => Rgb8::color(c.width, c.height, &c.coverage, &c.value),
        }
    }

    /// Mean over covered pixels of the value (AO) or of the channel mean (colour).
    pub fn mean(&self) -> f64 {
        let (sum, n) = match self {
            Output::Ao(a) => (0..a.value.len())
                .filter(|&k| a.coverage[k])
                .fold((0.0, 0), |(s, n), k| (s + a.value[k] as f64, n + 1)),
            Output::Color(c) => (0..c.value.len())
                .filter(|&k| c.coverage[k])
                .fold((0.0, 0), |(s, n), k| {
                    (s + c.value[k].element_sum() as f64 / 3.0, n + 1)
                }),
        };
        sum / (n as f64).max(1.0)
    }
}
