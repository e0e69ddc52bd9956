//! `figures/` and `report.html`: every figure is well-formed SVG with its title, axis labels
//! and series, every PNG decodes and is not blank, the options select what is written, and
//! the report is self-contained and holds every figure and table.

use crate::{run_ok, TestDir};
use std::path::{Path, PathBuf};

/// The figures of `study paper`, with texts each must contain (title words, axis labels with
/// units).
pub const FIGURES: [(&str, &[&str]); 13] = [
    (
        "road",
        &[
            "Road",
            "Spatial frequency n (cycles/m)",
            "Track PSD Gd(n) (m³)",
            "class A",
        ],
    ),
    (
        "battery_positions",
        &[
            "Battery positions",
            "x, forward (m)",
            "y, left (m)",
            "body CG",
        ],
    ),
    (
        "psd_speeds",
        &[
            "Response PSD",
            "Frequency (Hz)",
            "Heave PSD (m²/Hz)",
            "Roll PSD (rad²/Hz)",
            "Pitch PSD (rad²/Hz)",
            "18 m/s",
        ],
    ),
    (
        "psd_map",
        &[
            "over speed and frequency",
            "Frequency (Hz)",
            "Speed (m/s)",
            "Heave PSD (m²/Hz)",
            "wheelbase filter",
        ],
    ),
    (
        "frf_bode",
        &[
            "FRF magnitude",
            "Frequency (Hz)",
            "|H| heave (m/m)",
            "|H| roll (rad/m)",
            "|H| pitch (rad/m)",
            "u4 rear left",
            "wheel hop / tramp",
            "dotted: wheels",
        ],
    ),
    (
        "rms_vs_speed",
        &[
            "RMS",
            "Speed (m/s)",
            "Heave RMS (mm)",
            "Roll RMS (deg)",
            "Pitch RMS (deg)",
            "case 9",
        ],
    ),
    (
        "static_rms",
        &[
            "Static equilibrium",
            "(a) static heave, case 1 =",
            "(f) RMS pitch, case 1 =",
            "Δ static heave (mm)",
            "Δ static roll (deg)",
            "Δ static pitch (deg)",
            "Δ heave RMS vs case 1 (%)",
            "Case",
        ],
    ),
    (
        "index_ranked",
        &[
            "Compound vibration index",
            "#1 case",
            "Rank and case",
            "normalised heave",
        ],
    ),
    (
        "battery_comfort",
        &[
            "Compound vibration index battery-comfort",
            "normalised battery acc",
            "normalised seat acc",
            "#1 case",
        ],
    ),
    (
        "comfort",
        &[
            "ISO 2631-1 seat comfort",
            "(a) vibration total value",
            "(b) Wk-weighted vertical seat acceleration",
            "Total value (m/s²)",
            "not uncomfortable ↓  (0.315 m/s²)",
            "case 9",
        ],
    ),
    (
        "road_holding",
        &[
            "Road holding",
            "(a) road-holding margin",
            "(b) RMS suspension travel",
            "Margin (σ to lift-off)",
            "Suspension travel RMS (mm)",
            "case 3 (= 2, circles)",
        ],
    ),
    (
        "rank_stability",
        &[
            "Rank stability",
            "(a) index paper",
            "(b) index battery-comfort",
            "leave one case out",
            "fraction keeping the rank",
        ],
    ),
    (
        "mode_shapes",
        &[
            "mode shapes",
            "dominant heave",
            "dominant roll",
            "dominant pitch",
            "x, forward (m)",
        ],
    ),
];

fn out(dir: &TestDir) -> PathBuf {
    dir.join("out")
}

/// Parses an SVG file, failing the test if it is not well-formed XML with an `svg` root.
pub fn svg_texts(path: &Path) -> (String, Vec<String>) {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{} is not well-formed XML: {e}", path.display()));
    assert_eq!(
        doc.root_element().tag_name().name(),
        "svg",
        "{}",
        path.display()
    );
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    (text, texts)
}

/// Checks that a standalone SVG carries its font: an `@font-face` in a `<style>` in `<defs>`
/// for the family every `<text>` asks for first, whose data URL decodes to a WOFF2 or TrueType
/// font whose cmap covers every character of every `<text>`.
pub fn assert_svg_embeds_its_font(path: &Path) {
    let (svg, _) = svg_texts(path);
    let doc = roxmltree::Document::parse(&svg).expect("well-formed");
    let style = doc
        .descendants()
        .find(|n| {
            n.has_tag_name("style")
                && n.parent().is_some_and(|p| p.has_tag_name("defs"))
                && n.text().is_some_and(|t| t.contains("@font-face"))
        })
        .unwrap_or_else(|| panic!("{}: no @font-face in <defs><style>", path.display()));
    let css = style.text().unwrap();
    let family = between(css, "font-family:\"", "\"").expect("a quoted family");
    let data = between(css, ";base64,", ")").expect("a base64 data URL");
    let font = base64_decode(data);
    let cmap = match &font[..4] {
        b"wOF2" => woff2_table(&font, 0),
        b"\0\x01\0\0" => sfnt_table(&font, b"cmap"),
        m => panic!("{}: embedded font has magic {m:?}", path.display()),
    };
    let cmap = ttf_parser::cmap::Table::parse(&cmap).expect("the font's cmap parses");
    let covered = |c: char| {
        cmap.subtables
            .into_iter()
            .any(|t| t.is_unicode() && t.glyph_index(c as u32).is_some_and(|g| g.0 != 0))
    };
    let mut texts = 0;
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        texts += 1;
        let first = t
            .attribute("font-family")
            .and_then(|f| f.split(',').next())
            .map(|f| f.trim().trim_matches(['"', '\'']));
        assert_eq!(first, Some(family), "{}: text's font", path.display());
        // Line breaks and tabs in the markup render as spaces (SVG's default `xml:space`).
        let s = t.text().unwrap_or("").trim();
        for c in s.chars().filter(|c| !matches!(c, '\n' | '\r' | '\t')) {
            assert!(
                covered(c),
                "{}: `{c}` (U+{:04X}) in `{s}` is not in the embedded font: add it to \
                 assets/fonts/make_subset.sh and rerun it",
                path.display(),
                c as u32
            );
        }
    }
    assert!(texts > 0, "{}: no text", path.display());
}

fn between<'a>(s: &'a str, start: &str, end: &str) -> Option<&'a str> {
    let s = &s[s.find(start)? + start.len()..];
    Some(&s[..s.find(end)?])
}

fn base64_decode(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {:?}", c as char),
    };
    let s = s.trim_end_matches('=').as_bytes();
    let mut out = Vec::with_capacity(s.len() * 3 / 4);
    for chunk in s.chunks(4) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &c)| n | (val(c) as u32) << (18 - 6 * i));
        out.extend(&n.to_be_bytes()[1..chunk.len()]);
    }
    out
}

fn be(b: &[u8], at: usize, n: usize) -> usize {
    b[at..at + n].iter().fold(0, |v, &x| v << 8 | x as usize)
}

/// A table of a TrueType file, by tag.
fn sfnt_table(font: &[u8], tag: &[u8; 4]) -> Vec<u8> {
    (0..be(font, 4, 2))
        .map(|i| 12 + 16 * i)
        .find(|&r| &font[r..r + 4] == tag)
        .map(|r| font[be(font, r + 8, 4)..][..be(font, r + 12, 4)].to_vec())
        .unwrap_or_else(|| panic!("no {tag:?} table"))
}

/// A table of a WOFF2 file by its known-tag index (0: cmap), out of the Brotli stream that
/// holds every table in directory order (W3C WOFF2 §5, §4.2); the table must not be one of
/// the transformed ones (glyf, loca, hmtx).
fn woff2_table(font: &[u8], known_tag: u8) -> Vec<u8> {
    assert_eq!(be(font, 8, 4), font.len(), "WOFF2 length field");
    let base128 = |p: &mut usize| {
        let mut v = 0usize;
        loop {
            let b = font[*p];
            *p += 1;
            v = v << 7 | (b & 0x7f) as usize;
            if b & 0x80 == 0 {
                return v;
            }
        }
    };
    let mut p = 48;
    let (mut at, mut found) = (0, None);
    for _ in 0..be(font, 12, 2) {
        let flags = font[p];
        p += 1;
        let tag = flags & 0x3f;
        if tag == 0x3f {
            p += 4;
        }
        let orig = base128(&mut p);
        let version = flags >> 6;
        // glyf (10) and loca (11) are transformed unless version 3; the rest unless version 0.
        let transformed = if tag == 10 || tag == 11 {
            version != 3
        } else {
            version != 0
        };
        let len = if transformed { base128(&mut p) } else { orig };
        if tag == known_tag {
            assert!(!transformed);
            found = Some((at, len));
        }
        at += len;
    }
    let mut data = Vec::new();
    std::io::Read::read_to_end(
        &mut brotli_decompressor::Decompressor::new(&font[p..p + be(font, 20, 4)], 4096),
        &mut data,
    )
    .expect("the WOFF2 stream decompresses");
    assert_eq!(data.len(), at, "the tables fill the stream");
    let (at, len) = found.expect("the table is present");
    data[at..at + len].to_vec()
}

/// The polylines of an SVG: (stroke colour, number of points).
pub fn polylines(svg: &str) -> Vec<(String, usize)> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed");
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            (
                n.attribute("stroke").unwrap_or("").to_string(),
                n.attribute("points")
                    .unwrap_or("")
                    .split_whitespace()
                    .count(),
            )
        })
        .collect()
}

/// Decodes a PNG and checks it is a real picture: its size, many colours, and a good share
/// of pixels that are not the white background.
pub fn assert_png_not_blank(path: &Path, min_width: u32) {
    let file =
        std::fs::File::open(path).unwrap_or_else(|e| panic!("cannot open {}: {e}", path.display()));
    let mut dec = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap_or_else(|e| panic!("{} does not decode: {e}", path.display()));
    let mut buf = vec![0; dec.output_buffer_size()];
    let info = dec
        .next_frame(&mut buf)
        .unwrap_or_else(|e| panic!("{} does not decode: {e}", path.display()));
    assert!(
        info.width >= min_width,
        "{}: {} px wide",
        path.display(),
        info.width
    );
    let ch = info.color_type.samples();
    let px = &buf[..info.buffer_size()];
    let mut colours = std::collections::HashSet::new();
    let mut non_white = 0usize;
    let n = px.len() / ch;
    for p in px.chunks(ch) {
        let rgb = (p[0], p[1.min(ch - 1)], p[2.min(ch - 1)]);
        colours.insert(rgb);
        if rgb.0 < 240 || rgb.1 < 240 || rgb.2 < 240 {
            non_white += 1;
        }
    }
    assert!(
        colours.len() >= 16,
        "{}: only {} distinct colours",
        path.display(),
        colours.len()
    );
    assert!(
        non_white * 100 >= n,
        "{}: only {non_white} of {n} pixels are not background",
        path.display()
    );
}

/// The largest PNG a figure may be (README.md, "Figures and report"): they are indexed-colour
/// where at most 256 colours are used and deflated at the best level.
pub const MAX_PNG_BYTES: u64 = 300_000;
/// The largest SVG a figure may be: the heat map, with its 3 × 46 × 128 cells, is the largest.
pub const MAX_SVG_BYTES: usize = 2_500_000;

/// The figure `id`'s PNG and SVG under `figs` are within the stated sizes.
pub fn assert_sizes(figs: &Path, id: &str) {
    let png = std::fs::metadata(figs.join(format!("{id}.png")))
        .map(|m| m.len())
        .unwrap_or(0);
    assert!(
        png > 0 && png <= MAX_PNG_BYTES,
        "{id}.png is {png} bytes (limit {MAX_PNG_BYTES})"
    );
    let svg = std::fs::metadata(figs.join(format!("{id}.svg")))
        .map(|m| m.len())
        .unwrap_or(0);
    assert!(
        svg > 0 && svg as usize <= MAX_SVG_BYTES,
        "{id}.svg is {svg} bytes (limit {MAX_SVG_BYTES})"
    );
}

clitest!(every_figure_is_svg_and_png_with_its_labels, |dir, cmd| {
    run_ok(cmd.args(["study", "paper", "--out", "out", "-q", "--rank-draws", "0"]));
    let figs = out(&dir).join("figures");
    for (id, want) in FIGURES {
        let (_, texts) = svg_texts(&figs.join(format!("{id}.svg")));
        let all = texts.join("\n");
        for w in want {
            assert!(
                all.contains(w),
                "{id}.svg lacks the text `{w}`; it has:\n{all}"
            );
        }
        assert_png_not_blank(&figs.join(format!("{id}.png")), 1000);
        assert_svg_embeds_its_font(&figs.join(format!("{id}.svg")));
        assert_sizes(&figs, id);
        // Log frequency axes label 2 and 5 between the decades.
        if ["psd_speeds", "frf_bode", "psd_map"].contains(&id) {
            for t in ["2", "5", "20"] {
                assert!(
                    texts.iter().any(|x| x == t),
                    "{id}.svg: no tick label `{t}`"
                );
            }
        }
    }
    // Nothing else, and no temporary files left by the atomic writes.
    let mut want: Vec<String> = FIGURES
        .iter()
        .flat_map(|(id, _)| [format!("{id}.png"), format!("{id}.svg")])
        .collect();
    want.sort();
    assert_eq!(dir.listing("out/figures"), want);
});

clitest!(
    rms_figure_has_one_line_per_case_in_each_panel,
    |dir, cmd| {
        run_ok(cmd.args(["study", "paper", "--out", "out", "-q", "--rank-draws", "0"]));
        let svg = dir.read("out/figures/rms_vs_speed.svg");
        // A series is a polyline through all 46 speeds; mesh lines and legend keys have 2 points.
        let series: Vec<(String, usize)> =
            polylines(&svg).into_iter().filter(|p| p.1 == 46).collect();
        assert_eq!(series.len(), 3 * 9, "3 panels × 9 cases: {series:?}");
        for panel in series.chunks(9) {
            let colours: std::collections::HashSet<&String> = panel.iter().map(|p| &p.0).collect();
            assert_eq!(colours.len(), 9, "each case its own colour: {panel:?}");
        }
    }
);

clitest!(
    psd_figures_have_a_line_per_speed_and_a_cell_per_speed_and_frequency,
    |dir, cmd| {
        run_ok(cmd.args(["study", "paper", "--out", "out", "-q", "--rank-draws", "0"]));
        let svg = dir.read("out/figures/psd_speeds.svg");
        // Five report speeds, each a long line in each panel (broken only outside the road band
        // and in notches below the axis).
        let long: Vec<String> = polylines(&svg)
            .into_iter()
            .filter(|p| p.1 > 50)
            .map(|p| p.0)
            .collect();
        let colours: std::collections::HashSet<&String> = long.iter().collect();
        assert_eq!(colours.len(), 5, "one colour per report speed");
        let (_, texts) = svg_texts(&dir.join("out/figures/psd_speeds.svg"));
        for v in ["3 m/s", "10 m/s", "18 m/s", "27 m/s", "40 m/s"] {
            assert_eq!(
                texts.iter().filter(|t| *t == v).count(),
                3,
                "legend `{v}` in 3 panels"
            );
        }
        // The map: 46 speeds × 128 frequencies per panel, three panels (plus background and
        // colour-bar rectangles), within the stated size.
        let map = dir.read("out/figures/psd_map.svg");
        let rects = map.matches("<rect").count();
        assert!(rects >= 3 * 46 * 128, "{rects} rectangles in psd_map.svg");
        assert!(
            map.len() <= MAX_SVG_BYTES,
            "psd_map.svg is {} bytes",
            map.len()
        );
        // The FRF: four inputs in each of three panels.
        let (_, texts) = svg_texts(&dir.join("out/figures/frf_bode.svg"));
        for u in [
            "u1 front right",
            "u2 front left",
            "u3 rear right",
            "u4 rear left",
        ] {
            assert_eq!(texts.iter().filter(|t| *t == u).count(), 3, "legend `{u}`");
        }
    }
);

clitest!(battery_figure_numbers_every_case, |dir, cmd| {
    run_ok(cmd.args(["study", "paper", "--out", "out", "-q", "--rank-draws", "0"]));
    let svg = dir.read("out/figures/battery_positions.svg");
    assert_eq!(svg.matches("<circle").count(), 9, "one disc per case");
    let (_, texts) = svg_texts(&dir.join("out/figures/battery_positions.svg"));
    for c in 1..=9 {
        assert!(
            texts.iter().any(|t| *t == c.to_string()),
            "case {c} is numbered"
        );
    }
    let (_, texts) = svg_texts(&dir.join("out/figures/index_ranked.svg"));
    let ranked = texts
        .iter()
        .filter(|t| t.starts_with('#') && t.contains(" case "))
        .count();
    assert_eq!(ranked, 9, "every case ranked: {texts:?}");
});

clitest!(figure_options_select_the_files, |dir, cmd| {
    run_ok(cmd.args([
        "study",
        "paper",
        "--out",
        "svg",
        "-q",
        "--figures",
        "svg",
        "--rank-draws",
        "0",
    ]));
    let l = dir.listing("svg/figures");
    assert_eq!(l.len(), FIGURES.len());
    assert!(l.iter().all(|n| n.ends_with(".svg")), "{l:?}");
    run_ok(dir.command().args([
        "study",
        "paper",
        "--out",
        "png",
        "-q",
        "--figures",
        "png",
        "--rank-draws",
        "0",
    ]));
    let l = dir.listing("png/figures");
    assert_eq!(l.len(), FIGURES.len());
    assert!(l.iter().all(|n| n.ends_with(".png")), "{l:?}");
    // The report inlines the SVGs whatever the file format.
    assert_eq!(
        dir.read("png/report.html")
            .matches("<figure id=\"fig-")
            .count(),
        FIGURES.len()
    );
    run_ok(dir.command().args([
        "study",
        "paper",
        "--out",
        "none",
        "-q",
        "--no-figures",
        "--rank-draws",
        "0",
    ]));
    assert!(!dir.join("none/figures").exists());
    let html = dir.read("none/report.html");
    assert!(html.contains("--no-figures"));
    assert!(html.contains("id=\"table-ranking\""));
});

/// The element ids the report must hold: one figure each, and its tables.
pub fn report_ids(compare: bool) -> Vec<String> {
    let mut ids: Vec<String> = FIGURES.iter().map(|(id, _)| format!("fig-{id}")).collect();
    ids.extend(
        [
            "table-ranking",
            "table-vehicle",
            "table-cases",
            "road",
            "conventions",
            // The decision quantities (issue 15) and the ranking (issue 12).
            "comfort",
            "table-comfort",
            "index-spread",
            "table-spread",
            "battery-comfort",
            "table-battery-comfort",
            "road-holding",
            "table-road-holding",
            "exceedance",
            "table-exceedance",
            "modes",
            "table-modes",
            "outputs",
            "table-outputs",
            "rank-stability",
            "table-rank-stability",
        ]
        .map(String::from),
    );
    if compare {
        ids.push("fig-formulations".into());
        ids.push("table-formulations".into());
    }
    ids
}

clitest!(report_is_self_contained_and_complete, |dir, cmd| {
    run_ok(cmd.args([
        "study",
        "paper",
        "--out",
        "out",
        "-q",
        "--compare-formulations",
        "--rank-draws",
        "0",
    ]));
    let html = dir.read("out/report.html");
    for id in report_ids(true) {
        assert!(html.contains(&format!("id=\"{id}\"")), "report lacks #{id}");
    }
    // Well-formed inline SVGs: each parses on its own.
    let mut n = 0;
    for part in html.split("<svg ").skip(1) {
        let end = part.find("</svg>").expect("closed svg") + "</svg>".len();
        roxmltree::Document::parse(&format!("<svg {}", &part[..end])).expect("inline SVG is XML");
        n += 1;
    }
    assert_eq!(
        n,
        FIGURES.len() + 1,
        "the figures and the formulation comparison"
    );
    // Self-contained: no scripts, nothing fetched; the only URLs are XML namespaces and the
    // embedded font's data URL.
    assert!(!html.contains("<script"), "no scripts");
    for bad in [
        "src=\"http",
        "href=\"http",
        "url(http",
        "@import",
        "<img",
        "<link",
    ] {
        assert!(!html.contains(bad), "report references `{bad}`");
    }
    assert!(
        html.contains("url(data:font/ttf;base64,"),
        "the font is embedded"
    );
    // Once: the report inlines the SVGs without their own copies of the subset.
    assert_eq!(html.matches("@font-face").count(), 1, "one embedded font");
    assert!(
        !html.contains("font/woff2"),
        "no per-figure font in the report"
    );
    assert_svg_embeds_its_font(&dir.join("out/figures/formulations.svg"));
    assert!(html.contains("@media print"));
    assert!(html.contains("consistent") && html.contains("paper-as-printed"));
    let (_, texts) = svg_texts(&dir.join("out/figures/formulations.svg"));
    assert!(
        texts.iter().any(|t| t.contains("Pitch RMS change (%)")),
        "{texts:?}"
    );
});

clitest!(road_figure_on_a_profile_shows_both_tracks, |dir, cmd| {
    let example =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/paper_on_profile.toml");
    run_ok(
        cmd.args(["study"])
            .arg(&example)
            .args(["--out", "out", "-q", "--figures", "both"]),
    );
    let (_, texts) = svg_texts(&dir.join("out/figures/road.svg"));
    for w in [
        "(a) right track",
        "(b) left track",
        "Distance (m)",
        "Elevation (mm)",
        "right track (estimate)",
        "left track (estimate)",
    ] {
        assert!(
            texts.iter().any(|t| t.contains(w)),
            "road.svg lacks `{w}`: {texts:?}"
        );
    }
    let svg = dir.read("out/figures/road.svg");
    // Both tracks drawn as long lines (min/max envelope of the 2 km profile).
    let long = polylines(&svg).into_iter().filter(|p| p.1 > 1000).count();
    assert!(long >= 2, "{long} long polylines");
    assert_png_not_blank(&dir.join("out/figures/road.png"), 1000);
    assert_svg_embeds_its_font(&dir.join("out/figures/road.svg"));
});

clitest!(a_second_run_leaves_no_stale_figures, |dir, cmd| {
    run_ok(cmd.args([
        "study",
        "paper",
        "--out",
        "out",
        "-q",
        "--compare-formulations",
        "--rank-draws",
        "0",
    ]));
    assert_eq!(dir.listing("out/figures").len(), 2 * (FIGURES.len() + 1));
    // Another format: the other format's files of the first run are gone, and so is the
    // comparison figure of a run that no longer compares.
    run_ok(dir.command().args([
        "study",
        "paper",
        "--out",
        "out",
        "-q",
        "--figures",
        "svg",
        "--rank-draws",
        "0",
    ]));
    let l = dir.listing("out/figures");
    assert_eq!(l.len(), FIGURES.len(), "{l:?}");
    assert!(l.iter().all(|n| n.ends_with(".svg")), "{l:?}");
    // A file that is not ridespec's stays: the run that would replace the folder is refused
    // and leaves it as it was.
    dir.write("out/figures/mine.txt", "keep me");
    let err = crate::run_fails(dir.command().args([
        "study",
        "paper",
        "--out",
        "out",
        "-q",
        "--no-figures",
        "--rank-draws",
        "0",
    ]));
    assert!(err.contains("figures/mine.txt"), "{err}");
    assert_eq!(dir.listing("out/figures").len(), FIGURES.len() + 1);
    assert_eq!(dir.read("out/figures/mine.txt"), "keep me");
    std::fs::remove_file(dir.join("out/figures/mine.txt")).unwrap();
    run_ok(dir.command().args([
        "study",
        "paper",
        "--out",
        "out",
        "-q",
        "--no-figures",
        "--rank-draws",
        "0",
    ]));
    assert!(!dir.join("out/figures").exists());
});
