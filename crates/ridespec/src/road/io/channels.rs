//! Which channel of an ERD file is the left track and which the right: from the channel
//! labels, from a title naming both sides, or from the caller's [`ChannelOrder`].

use super::erd::{split_channels, Keyword, ERD_LABEL_KEYS};
use crate::error::{Error, Result};

/// Which ERD channel is which track when the file's labels do not say.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ChannelOrder {
    /// Channel 1 is the left track, channel 2 the right one (the default).
    #[default]
    LeftRight,
    /// Channel 1 is the right track, channel 2 the left one.
    RightLeft,
}

/// A wheel track named by a label.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Left,
    Right,
}

/// The side a channel label names, if it names exactly one.
fn side_of(label: &str) -> Option<Side> {
    let s: String = label
        .chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .map(|c| c.to_ascii_lowercase())
        .collect();
    let left = s.contains("left")
        || s.starts_with("lelev")
        || s.starts_with("lwp")
        || s == "l"
        || s == "lt";
    let right = s.contains("right")
        || s.starts_with("relev")
        || s.starts_with("rwp")
        || s == "r"
        || s == "rt";
    match (left, right) {
        (true, false) => Some(Side::Left),
        (false, true) => Some(Side::Right),
        _ => None,
    }
}

/// (left, right) channel indices from labels, when they tell.
fn sides_from_labels(labels: &[&str]) -> Option<(usize, usize)> {
    let mut lefts = Vec::new();
    let mut rights = Vec::new();
    for (i, l) in labels.iter().enumerate() {
        match side_of(l) {
            Some(Side::Left) => lefts.push(i),
            Some(Side::Right) => rights.push(i),
            None => {}
        }
    }
    match (lefts.as_slice(), rights.as_slice(), labels.len()) {
        (&[l], &[r], _) => Some((l, r)),
        (&[l], &[], 2) => Some((l, 1 - l)),
        (&[], &[r], 2) => Some((1 - r, r)),
        _ => None,
    }
}

/// (left, right) channel indices of a two-channel file from a title naming both sides.
fn sides_from_title(title: &str) -> Option<(usize, usize)> {
    let t = title.to_ascii_lowercase();
    match (t.find("left"), t.find("right")) {
        (Some(l), Some(r)) if l < r => Some((0, 1)),
        (Some(_), Some(_)) => Some((1, 0)),
        _ => None,
    }
}

/// (left, right) channel indices of a file of `nchan ≥ 2` channels.
pub(super) fn erd_sides(
    nchan: usize,
    header: &[Keyword],
    order: ChannelOrder,
) -> Result<(usize, usize)> {
    for key in ERD_LABEL_KEYS {
        if let Some(kw) = header.iter().find(|k| k.key.eq_ignore_ascii_case(key)) {
            if let Some(lr) = split_channels(kw.value, nchan).and_then(|l| sides_from_labels(&l)) {
                return Ok(lr);
            }
        }
    }
    if nchan == 2 {
        if let Some(kw) = header.iter().find(|k| k.key.eq_ignore_ascii_case("TITLE")) {
            if let Some(lr) = sides_from_title(kw.value) {
                return Ok(lr);
            }
        }
        return Ok(match order {
            ChannelOrder::LeftRight => (0, 1),
            ChannelOrder::RightLeft => (1, 0),
        });
    }
    Err(Error::parse(
        2,
        format!(
            "{nchan} channels and no channel labels (LABELS, SHORTNAM, LONGNAME) saying which \
             is the left and which the right track"
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::io::read_erd;
    use crate::road::io::test_support::parse_line;

    #[test]
    fn erd_order_by_option_when_unlabelled() {
        let t = "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nTITLE   untitled\nEND\n1 2\n3 4\n";
        let lr = read_erd(t, ChannelOrder::LeftRight).unwrap();
        assert_eq!(
            (lr.left_m.clone(), lr.right_m.clone()),
            (vec![1.0, 3.0], vec![2.0, 4.0])
        );
        let rl = read_erd(t, ChannelOrder::RightLeft).unwrap();
        assert_eq!((rl.left_m, rl.right_m), (vec![2.0, 4.0], vec![1.0, 3.0]));
        assert_eq!(ChannelOrder::default(), ChannelOrder::LeftRight);
    }

    #[test]
    fn erd_order_by_labels_overrides_option() {
        let cases = [
            "LABELS  RElev, LElev",
            "SHORTNAMRElev   LElev",
            "LONGNAMERight wheel path            Left wheel path",
            "SHORTNAMRWP     Elev",
            "LABELS  R L",
        ];
        for kw in cases {
            let t = format!("ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\n{kw}\nEND\n1 2\n3 4\n");
            let p = read_erd(&t, ChannelOrder::LeftRight).unwrap();
            assert_eq!(p.left_m, vec![2.0, 4.0], "{kw}");
            assert_eq!(p.right_m, vec![1.0, 3.0], "{kw}");
        }
    }

    #[test]
    fn erd_order_by_title() {
        let t =
            "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nTITLE   Right and left elevation\nEND\n1 2\n3 4\n";
        let p = read_erd(t, ChannelOrder::LeftRight).unwrap();
        assert_eq!(p.left_m, vec![2.0, 4.0]);
        assert_eq!(p.right_m, vec![1.0, 3.0]);
        // The title is kept.
        assert_eq!(p.keywords[0].1, "Right and left elevation");
    }

    #[test]
    fn erd_three_unlabelled_channels_is_an_error() {
        let t = "ERDFILEV2.00\n3,2,-1,1,5,0.1,-1,\nEND\n1 2 3\n3 4 5\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 2);
    }
}
