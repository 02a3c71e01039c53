use super::*;

/// A small `[fem]` case: two layers, a rail on pads, embedded sleepers, one receiver.
const CASE: &str = "[train]\naxles = [{ position = 0.0, load = 180e3 }]\n\
    [fem]\nspeed = 40.0\nduration = 0.05\n\
    [fem.mesh]\nlength = 6.0\nwidth = 3.0\nx_element = 0.3\ny_element = 0.25\n\
    [[fem.layers]]\nthickness = 0.6\nelement_size = 0.3\nyoungs_modulus = 130e6\n\
    poisson_ratio = 0.3\ndensity = 1800\n\
    [[fem.layers]]\nthickness = 1.5\nelement_size = 0.5\nyoungs_modulus = 60e6\n\
    poisson_ratio = 0.3\ndensity = 1600.0\n\
    [fem.rail]\nbending_stiffness = 6.45e6\nmass = 60.0\n\
    [fem.railpads]\nstiffness = 150e6\ndamping = 20e3\n\
    [fem.sleepers]\nwidth = 0.3\nhalf_length = 1.25\nheight = 0.3\nmass = 250.0\n\
    [[fem.receivers]]\nname = \"ground\"\nkind = \"ground\"\nx = 3.0\ny = 1.0\n";

fn refusal(text: &str) -> String {
    match Case::parse(text) {
        Ok(case) => fem_cases(&case).err().expect("refused").to_string(),
        Err(e) => e.to_string(),
    }
}

/// The same number out of range is refused with the same message from the case file (read
/// against the table) and from a library caller's [`FemSpec`] (`FemSpec::validate`).
#[test]
fn a_value_out_of_range_reads_the_same_from_the_file_and_the_library() {
    let case = Case::parse(CASE).unwrap();
    assert_eq!(fem_cases(&case).unwrap().len(), 1);
    let mut spec = fem_spec(&case, case.raw.fem.as_ref().unwrap()).unwrap();
    spec.speed = 40.0;
    spec.layers[1].material.density = 0.5;
    let (train, _) = train(&case, "fem").unwrap();
    let library = spec.validate(&train).unwrap_err().to_string();
    let file = refusal(&CASE.replace("density = 1600.0", "density = 0.5"));
    assert_eq!(file, library);
    assert!(file.starts_with("fem.layers[2].density = 0.5: outside the range"));
}

/// The core's choices read their case-file names; a name outside them is refused naming the
/// key and the names, those a key does not take among them (a free base) included.
#[test]
fn choices_are_read_by_name_and_a_wrong_one_lists_them() {
    let with = |old: &str, new: &str| refusal(&CASE.replace(old, new));
    let speed = "speed = 40.0\n";
    let cases = [
        (
            format!("{speed}base = \"free\"\n"),
            "fem.base = \"free\": must be \"fixed\" or \"absorbing\"",
        ),
        (
            format!("{speed}precision = \"half\"\n"),
            "fem.precision = \"half\": must be \"double\" or \"single\"",
        ),
        (
            format!("{speed}stiffness_damping = \"foo\"\n"),
            "fem.stiffness_damping = \"foo\": must be \"full\" or \"shear\"",
        ),
    ];
    for (new, message) in &cases {
        assert_eq!(with(speed, new), *message);
    }
    let sleepers = "mass = 250.0\n";
    assert_eq!(
        with(sleepers, "mass = 250.0\nbending = \"soft\"\n"),
        "fem.sleepers.bending = \"soft\": must be \"rigid\" or \"beam\""
    );
    assert_eq!(
        with(sleepers, "mass = 250.0\nkind = \"loose\"\n"),
        "fem.sleepers.kind = \"loose\": must be \"embedded\" or \"flexible\""
    );
    let unknown = with(sleepers, "mass = 250.0\ncolour = 1\n");
    assert!(unknown.contains("unknown field `colour`"), "{unknown}");
    let given = Case::parse(&CASE.replace(speed, "speed = 40.0\nsides = \"fixed\"\n")).unwrap();
    let spec = fem_spec(&given, given.raw.fem.as_ref().unwrap()).unwrap();
    assert_eq!((spec.base, spec.sides), (Face::Fixed, Face::Fixed));
}
