use super::*;

/// A 2 x 1 x 1 grid.
fn layout() -> Layout {
    Layout {
        x: vec![0.0, 1.0, 2.0],
        y: vec![0.0, 1.0],
        z: vec![0.0, 1.0],
        top_depth: vec![0.0; 6],
        material: vec![0, VOID],
    }
}

#[test]
fn the_writer_writes_every_snapshot_before_finish_returns() {
    let dir = std::env::temp_dir().join(format!("critvel-snapshots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut writer = Writer::start(layout()).unwrap();
    for n in 0..5 {
        writer.send(Job::Surface {
            path: dir.join(format!("s{n}.vtr")),
            displacement: vec![n as f64; 18],
        });
    }
    writer.send(Job::Volume {
        path: dir.join("v.vtr"),
        u: vec![1.0; 36],
        v: Some(vec![2.0; 36]),
    });
    writer.finish().unwrap();
    for n in 0..5 {
        let text = std::fs::read(dir.join(format!("s{n}.vtr"))).unwrap();
        assert!(text.starts_with(b"<?xml"), "s{n}.vtr");
    }
    assert!(dir.join("v.vtr").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_first_failure_stops_the_snapshots_and_is_reported_at_the_end() {
    let missing = std::env::temp_dir()
        .join(format!("critvel-no-such-folder-{}", std::process::id()))
        .join("first.vtr");
    let mut writer = Writer::start(layout()).unwrap();
    writer.send(Job::Volume {
        path: missing.clone(),
        u: vec![0.0; 36],
        v: None,
    });
    // The writer notices the failure on its own thread; snapshots still sent are dropped.
    while writer.ok() {
        std::thread::yield_now();
    }
    writer.send(Job::Surface {
        path: missing.with_file_name("second.vtr"),
        displacement: vec![0.0; 18],
    });
    let e = format!("{:#}", writer.finish().unwrap_err());
    assert!(e.contains("first.vtr"), "{e}");
    assert!(!e.contains("second.vtr"), "{e}");
    assert!(writer.finish().is_ok(), "reported once");
}
