//! Texture images from PNG or JPEG bytes (a file beside an OBJ, a glTF buffer view or a `data:`
//! URI), with the sizes checked from the header before anything is decoded.
//!
//! Every image becomes 8-bit RGBA: 16-bit PNG channels are rounded to 8 bits (the sRGB decode
//! of [`super::texture`] works on 8-bit codes), grey images are expanded to RGB, and alpha is
//! kept but never read.

use std::io::Cursor;

use image::ImageFormat;

use crate::scene::texture::TextureImage;

/// Largest accepted texture side, texels.
pub const MAX_TEXTURE_SIDE: u32 = 8192;

/// Largest total of texels over one mesh's images: 30 Mi (120 MiB at four bytes), so that
/// they and their records fit the GPU's default storage-buffer binding (128 MiB).
pub const MAX_TEXELS: u64 = 30 << 20;

/// Decode `bytes` as a PNG or JPEG image named `name` (for messages). `mime` is the glTF
/// `mimeType` where one was given; the bytes' signature decides otherwise. Returns a message
/// (without the name) on failure.
pub fn decode(bytes: &[u8], name: &str, mime: Option<&str>) -> Result<TextureImage, String> {
    let format = match mime {
        Some("image/png") => ImageFormat::Png,
        Some("image/jpeg") => ImageFormat::Jpeg,
        Some(other) => {
            return Err(format!(
                "unsupported image type `{other}` (ssgi reads image/png and image/jpeg)"
            ));
        }
        None => match image::guess_format(bytes) {
            Ok(f @ (ImageFormat::Png | ImageFormat::Jpeg)) => f,
            Ok(other) => {
                return Err(format!(
                    "unsupported image format {other:?} (ssgi reads PNG and JPEG)"
                ));
            }
            Err(_) => {
                return Err("not a PNG or JPEG image (unrecognised signature)".into());
            }
        },
    };
    let reader = image::ImageReader::with_format(Cursor::new(bytes), format);
    let (width, height) = reader
        .into_dimensions()
        .map_err(|e| format!("cannot read the {format:?} header: {e}"))?;
    check_size(width, height)?;
    let decoded = image::load_from_memory_with_format(bytes, format)
        .map_err(|e| format!("cannot decode the {format:?} image: {e}"))?;
    let rgba = decoded.to_rgba8();
    Ok(TextureImage {
        name: name.to_string(),
        width,
        height,
        texels: rgba.pixels().map(|p| p.0).collect(),
    })
}

/// A texture's sides must be in 1..=[`MAX_TEXTURE_SIDE`].
fn check_size(width: u32, height: u32) -> Result<(), String> {
    if width == 0 || height == 0 || width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
        return Err(format!(
            "texture is {width}×{height}; ssgi accepts sides of 1 to {MAX_TEXTURE_SIDE} texels"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png(width: u32, height: u32) -> Vec<u8> {
        let img = image::RgbImage::from_fn(width, height, |x, y| image::Rgb([x as u8, y as u8, 7]));
        let mut bytes = Vec::new();
        img.write_to(&mut Cursor::new(&mut bytes), ImageFormat::Png)
            .expect("encode");
        bytes
    }

    #[test]
    fn decodes_png_to_rgba8() {
        let t = decode(&png(3, 2), "t", None).expect("decode");
        assert_eq!((t.width, t.height, t.texels.len()), (3, 2, 6));
        assert_eq!(t.texels[5], [2, 1, 7, 255]);
    }

    #[test]
    fn refuses_what_it_cannot_read() {
        let e = decode(b"BM not really", "t", None).unwrap_err();
        assert!(
            e.contains("unsupported image format") || e.contains("not a PNG"),
            "{e}"
        );
        let e = decode(&png(2, 2), "t", Some("image/webp")).unwrap_err();
        assert!(e.contains("image/webp"), "{e}");
        let mut broken = png(4, 4);
        broken.truncate(broken.len() / 2);
        let e = decode(&broken, "t", None).unwrap_err();
        assert!(e.contains("cannot"), "{e}");
    }

    #[test]
    fn refuses_a_huge_texture_from_its_header() {
        let e = decode(&png(MAX_TEXTURE_SIDE + 1, 1), "t", None).unwrap_err();
        assert!(e.contains("8193×1"), "{e}");
    }
}
