use super::*;

#[test]
fn every_track_key_names_known_kinds() {
    for (key, kinds) in TRACK_KEYS {
        for kind in *kinds {
            assert!(TRACK_KINDS.contains(kind), "{key}: unknown kind {kind}");
        }
    }
    assert!(track_kind_has_key("slab", "slab_layers"));
    assert!(!track_kind_has_key("beam", "railpad_stiffness"));
    let mut t = TrackSection::default();
    t.set("ballast_height", 0.3).unwrap();
    assert_eq!(t.given_keys(), ["ballast_height"]);
    assert!(t.set("slab_layers", 1.0).is_err());
}
