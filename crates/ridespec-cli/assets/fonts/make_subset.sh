#!/usr/bin/env bash
# Regenerates DejaVuSans-subset.woff2, the font every standalone figure SVG embeds, from the
# full DejaVuSans.ttf beside it (the PNGs and report.html use the full font):
#   pip install fonttools brotli   # made with fonttools 4.69.1, brotli 1.2.1
#   crates/ridespec-cli/assets/fonts/make_subset.sh
#
# The subset covers printable ASCII plus the non-ASCII characters figure text can hold (units,
# Greek symbols, math operators, dashes and arrows) with margin; the figure tests fail if a
# figure ever emits a character outside it. After changing UNICODES, rerun this script and
# commit the new .woff2.
#
# Licence: the Bitstream Vera licence (LICENSE-DejaVu.txt) permits modified copies of the font
# as long as their names contain neither "Bitstream" nor "Vera". The subset keeps the name
# "DejaVu Sans" and the full name table (copyright, trademark and licence notices). Hinting is
# dropped: the PNGs are rasterised unhinted too, and the file is half the size.
set -euo pipefail
cd "$(dirname "$0")"

UNICODES=(
  U+0020-007E # printable ASCII
  U+00A0-00FF # Latin-1 supplement: ² ³ ° µ · × ½ ± § é
  U+0131 U+0152-0153 # ı Œ œ
  U+0304 U+0307-0308 # combining macron, dot above, diaeresis (ż, ẍ)
  U+0391-03A1 U+03A3-03A9 U+03B1-03C9 U+03D1 U+03D5 # Greek: Δ Σ Φ Ω ζ θ σ φ ω … ϑ ϕ
  U+2002-200A # en, em, thin and hair spaces
  U+2010-2022 # hyphens, en and em dashes, ‖, quotes, daggers, bullet
  U+2026 U+2030 U+2032-2033 # … ‰ ′ ″
  U+2070-2071 U+2074-208E # superscripts and subscripts: ⁰ ⁴ ⁻ ₀ ₁ …
  U+2190-2195 U+21D0-21D4 # arrows: ← ↑ → ↓ ↔ ↕ ⇐ ⇒ ⇔
  U+2202 U+2206 U+2211-2213 U+2215 U+2219-221A # ∂ ∆ ∑ − ∓ ∕ ∙ √
  U+221D-221E U+2220 U+222B # ∝ ∞ ∠ ∫
  U+2248 U+2260-2261 U+2264-2265 U+226A-226B U+22C5 # ≈ ≠ ≡ ≤ ≥ ≪ ≫ ⋅
  U+25B6 U+25BA U+FFFD # ▶ ► �
)

pyftsubset DejaVuSans.ttf \
  --unicodes="$(IFS=,; echo "${UNICODES[*]}")" \
  --no-hinting \
  --flavor=woff2 \
  --output-file=DejaVuSans-subset.woff2
