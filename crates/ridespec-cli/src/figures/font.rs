//! The font embedded in the SVGs and the report, as CSS `@font-face` rules with data URLs.
//!
//! A standalone SVG carries a subset of DejaVu Sans (the glyphs figure text uses, ~17 kB of
//! WOFF2, `assets/fonts/make_subset.sh`) so that it renders the same on a machine without the
//! font; `report.html` embeds the full font once and inlines the SVGs without their copies.

use super::common::FONT_FAMILY;
use std::sync::OnceLock;

/// DejaVu Sans cut to printable ASCII and the symbols figure text uses, WOFF2, generated from
/// `DejaVuSans.ttf` by `assets/fonts/make_subset.sh` (Bitstream Vera licence,
/// `assets/fonts/LICENSE-DejaVu.txt`). The figure tests check that every character of every
/// figure is in it.
pub static SUBSET_WOFF2: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.woff2");

/// The CSS family name of the embedded font: the first family of [`FONT_FAMILY`], which
/// plotters writes into every `<text>`, so the embedded face is the one text asks for first.
pub fn face_name() -> &'static str {
    FONT_FAMILY.split(',').next().unwrap_or(FONT_FAMILY).trim()
}

/// An `@font-face` rule for [`face_name`] from a font file embedded as a data URL: `mime` as
/// in `font/woff2`, `format` the CSS format name (`woff2`, `truetype`).
pub fn font_face(mime: &str, format: &str, bytes: &[u8]) -> String {
    format!(
        "@font-face {{ font-family:\"{}\"; src:url(data:{mime};base64,{}) format(\"{format}\"); }}",
        face_name(),
        base64(bytes)
    )
}

/// What every standalone SVG carries right after its opening tag: the subset's `@font-face`
/// in a `<style>` in `<defs>`. Encoded once per process; `report.html` strips it when it
/// inlines an SVG (see [`without_font`]).
pub fn svg_defs() -> &'static str {
    static DEFS: OnceLock<String> = OnceLock::new();
    DEFS.get_or_init(|| {
        format!(
            "\n<defs><style>{}</style></defs>",
            font_face("font/woff2", "woff2", SUBSET_WOFF2)
        )
    })
}

/// An SVG without the embedded subset, for a page that embeds the font itself.
pub fn without_font(svg: &str) -> String {
    svg.replacen(svg_defs(), "", 1)
}

/// Standard base64 (RFC 4648) with padding, for the data URLs.
fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut o = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for i in 0..4 {
            if i <= c.len() {
                o.push(T[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                o.push('=');
            }
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (raw, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(raw.as_bytes()), enc);
        }
    }

    #[test]
    fn the_subset_is_woff2_under_the_family_text_asks_for() {
        assert_eq!(&SUBSET_WOFF2[..4], b"wOF2");
        assert_eq!(face_name(), "DejaVu Sans");
        let d = svg_defs();
        assert!(d.contains("font-family:\"DejaVu Sans\""), "{}", &d[..80]);
        assert!(d.contains("url(data:font/woff2;base64,d09GMg"));
        assert_eq!(
            without_font(&format!("<svg>{d}<text/></svg>")),
            "<svg><text/></svg>"
        );
    }
}
