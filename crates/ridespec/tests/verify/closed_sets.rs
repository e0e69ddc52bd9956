//! The closed sets a user names in a study file or on a command line: every value's name reads
//! back as that value, and a name outside the set is refused with a message that lists the set.

use ridespec::model::Formulation;
use ridespec::road::coherence::CoherenceModel;
use ridespec::road::synth::SynthesisMethod;
use ridespec::road::{ClassBound, IsoClass};
use std::fmt::Display;
use std::str::FromStr;

/// Each value's `Display` parses back to it, and `bad` fails naming itself and every value.
fn round_trip<T>(all: &[T], bad: &str)
where
    T: FromStr<Err = ridespec::Error> + Display + PartialEq + std::fmt::Debug,
{
    for v in all {
        assert_eq!(&v.to_string().parse::<T>().unwrap(), v);
    }
    let reason = match bad.parse::<T>() {
        Err(ridespec::Error::InvalidParameter { reason, .. }) => reason,
        other => panic!("`{bad}` gave {other:?}"),
    };
    assert!(reason.contains(&format!("`{bad}`")), "{reason}");
    for v in all {
        assert!(
            reason.contains(&v.to_string()),
            "`{v}` not listed in: {reason}"
        );
    }
}

#[test]
fn every_closed_set_reads_back_its_names() {
    round_trip(&Formulation::ALL, "exact");
    round_trip(&IsoClass::ALL, "Z");
    round_trip(&ClassBound::ALL, "middle");
    round_trip(&SynthesisMethod::ALL, "fft");
    round_trip(&CoherenceModel::NAMED, "foo");
}

#[test]
fn names_are_the_documented_ones() {
    let names = |v: Vec<String>| v.join(" ");
    assert_eq!(
        names(Formulation::ALL.iter().map(|f| f.to_string()).collect()),
        "consistent paper-as-printed"
    );
    assert_eq!(
        names(IsoClass::ALL.iter().map(|c| c.name().to_string()).collect()),
        "A B C D E F G H"
    );
    assert_eq!(
        names(ClassBound::ALL.iter().map(|b| b.to_string()).collect()),
        "mean lower upper"
    );
    assert_eq!(
        names(SynthesisMethod::ALL.iter().map(|m| m.to_string()).collect()),
        "ifft sinusoid"
    );
    // The first of each list is the library's default.
    assert_eq!(Formulation::ALL[0], Formulation::default());
    assert_eq!(ClassBound::ALL[0], ClassBound::default());
    assert_eq!(SynthesisMethod::ALL[0], SynthesisMethod::default());
    assert_eq!(CoherenceModel::NAMED[0], CoherenceModel::default());
    // An ISO class reads case-insensitively, as study files always have.
    assert_eq!("c".parse::<IsoClass>().unwrap(), IsoClass::C);
}

#[test]
fn a_coherence_is_a_name_or_a_number() {
    assert_eq!(
        "-0.25".parse::<CoherenceModel>().unwrap(),
        CoherenceModel::Constant(-0.25)
    );
    assert_eq!(CoherenceModel::Constant(0.5).to_string(), "0.5");
    assert!(matches!(
        CoherenceModel::Isotropic.with(1.6, 2.0),
        ridespec::road::Coherence::Isotropic { track_spacing_m, waviness }
            if track_spacing_m == 1.6 && waviness == 2.0
    ));
    assert_eq!(
        CoherenceModel::Constant(0.3).with(1.6, 2.0),
        ridespec::road::Coherence::Constant(0.3)
    );
    // The range of a number is the road's check, not the parser's.
    let road = ridespec::road::RoadSpectrum::new(
        ridespec::road::TrackPsd::iso8608(IsoClass::A, ClassBound::Mean),
        CoherenceModel::Constant(1.5).with(1.6, 2.0),
        ridespec::road::DEFAULT_BAND_CPM,
    );
    assert!(road.is_err());
}

/// The comparison runs the one formulation that is not the study's.
#[test]
fn the_other_formulation_is_the_remaining_one() {
    for f in Formulation::ALL {
        let rest: Vec<Formulation> = Formulation::ALL.into_iter().filter(|&g| g != f).collect();
        assert_eq!(rest, vec![f.other()]);
        assert_eq!(f.other().other(), f);
    }
}
