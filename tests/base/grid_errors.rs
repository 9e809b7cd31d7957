//! Bad input gives typed errors, never a panic: malformed map files, start
//! or goal outside the map or blocked, unreachable goals.

use std::path::PathBuf;

use armplan::grid::movingai::{load_scenarios, parse_scenarios};
use armplan::grid::{
    CellState, Connectivity, DStarLite, GridAlgorithm, GridSearch, GridSettings,
    NavigationFunction, OccupancyGrid,
};
use armplan::Error;

fn tmp(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("armplan-grid-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn maps_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/maps"))
}

#[test]
fn ros_yaml_and_pgm_load() {
    let g = OccupancyGrid::from_file(maps_dir().join("office.yaml")).unwrap();
    let a = OccupancyGrid::from_file(maps_dir().join("office.txt")).unwrap();
    assert_eq!((g.width(), g.height()), (40, 18));
    assert_eq!(
        g.cells(),
        a.cells(),
        "the PGM and the ASCII map describe the same floor"
    );
    assert_eq!(g.resolution(), 0.1);
    assert_eq!(g.origin(), [-2.0, -1.0, 0.0]);
    assert_eq!(g.state(32, 15), Some(CellState::Unknown));
    // Negated: dark pixels become free.
    let neg = tmp(
        "neg.yaml",
        format!(
            "image: {}\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n",
            maps_dir().join("office.pgm").display()
        )
        .as_bytes(),
    );
    let n = OccupancyGrid::from_file(&neg).unwrap();
    assert_eq!(n.state(0, 0), Some(CellState::Free));
    assert_eq!(n.state(1, 1), Some(CellState::Occupied));
    // A plain PNG without YAML.
    let png = tmp("plain.png", &[]);
    image::GrayImage::from_fn(4, 3, |x, _| image::Luma([if x == 2 { 0 } else { 255 }]))
        .save(&png)
        .unwrap();
    let p = OccupancyGrid::from_file(&png).unwrap();
    assert_eq!((p.width(), p.height(), p.resolution()), (4, 3, 1.0));
    assert!(p.is_free(0, 0) && !p.is_free(2, 1));
}

#[test]
fn malformed_yaml_is_a_format_error() {
    let pgm = maps_dir().join("office.pgm");
    let cases = [
        "image: [unclosed\n".to_string(),
        "resolution: 0.1\norigin: [0, 0, 0]\n".to_string(), // no image
        format!("image: {}\nresolution: -1\norigin: [0, 0, 0]\n", pgm.display()),
        format!("image: {}\nresolution: 0.1\norigin: [0, 0]\n", pgm.display()),
        format!("image: {}\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 7\n", pgm.display()),
        format!("image: {}\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.9\noccupied_thresh: 0.1\n", pgm.display()),
        format!("image: {}\nresolution: 0.1\norigin: [0, 0, 0]\nmode: fancy\n", pgm.display()),
    ];
    for (k, c) in cases.iter().enumerate() {
        let p = tmp(&format!("bad{k}.yaml"), c.as_bytes());
        let e = OccupancyGrid::from_file(&p).unwrap_err();
        assert!(matches!(e, Error::Format { .. }), "case {k}: {e}");
        assert!(
            e.to_string().contains("bad"),
            "the message names the file: {e}"
        );
    }
    // The image it names does not exist.
    let p = tmp(
        "missing.yaml",
        b"image: nowhere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n",
    );
    assert!(matches!(
        OccupancyGrid::from_file(&p),
        Err(Error::Io { .. })
    ));
}

#[test]
fn malformed_pgm_is_a_format_error() {
    for (k, bytes) in [
        b"P5\n4 4\n255\n\x00\x01".to_vec(), // truncated
        b"P5\nfour 4\n255\n".to_vec(),
        b"not an image at all".to_vec(),
        Vec::new(),
    ]
    .iter()
    .enumerate()
    {
        let p = tmp(&format!("bad{k}.pgm"), bytes);
        let e = OccupancyGrid::from_file(&p).unwrap_err();
        assert!(matches!(e, Error::Format { .. }), "case {k}: {e}");
    }
    assert!(matches!(
        OccupancyGrid::from_file("/nonexistent/x.pgm"),
        Err(Error::Io { .. })
    ));
}

#[test]
fn malformed_movingai_map_is_a_format_error() {
    for (k, text) in [
        "type octile\nheight 2\nwidth 3\n..@\n...\n", // no `map` line
        "type octile\nheight 2\nwidth 3\nmap\n..@\n", // too few rows
        "type octile\nheight 2\nwidth 3\nmap\n..@\n....\n", // row too long
        "type octile\nheight 2\nwidth 3\nmap\n..@\n.x.\n", // unknown terrain
        "type octile\nheight -2\nwidth 3\nmap\n",     // bad number
        "type octile\nwidth 3\nmap\n...\n",           // no height
        "type octile\nheight 1\nwidth 3\nmap\n...\n...\n", // too many rows
        "",
    ]
    .iter()
    .enumerate()
    {
        let e = OccupancyGrid::from_movingai_str(text, "bad.map").unwrap_err();
        assert!(matches!(e, Error::Format { .. }), "case {k}: {e}");
    }
    assert!(matches!(
        parse_scenarios("version 1\n0\tm.map\t4\n", "s"),
        Err(Error::Format { .. })
    ));
    assert!(matches!(
        parse_scenarios("0 m.map 4 4 a 0 1 1 1.0\n", "s"),
        Err(Error::Format { .. })
    ));
    assert!(matches!(
        parse_scenarios("0 m.map 4 4 0 0 1 1 nan\n", "s"),
        Err(Error::Format { .. })
    ));
    assert!(matches!(
        load_scenarios("/nonexistent.scen"),
        Err(Error::Io { .. })
    ));
    // ASCII: ragged rows and unknown characters.
    assert!(matches!(
        OccupancyGrid::from_ascii_str("...\n..\n", "a"),
        Err(Error::Format { .. })
    ));
    assert!(matches!(
        OccupancyGrid::from_ascii_str("..%\n", "a"),
        Err(Error::Format { .. })
    ));
    assert!(matches!(
        OccupancyGrid::from_ascii_str("\n\n", "a"),
        Err(Error::Format { .. })
    ));
    assert!(matches!(
        OccupancyGrid::new(0, 5),
        Err(Error::InvalidArgument { .. })
    ));
}

fn small() -> OccupancyGrid {
    OccupancyGrid::from_ascii_str(
        "..#..\n\
         ..#..\n\
         ..#..\n",
        "<small>",
    )
    .unwrap()
}

#[test]
fn start_or_goal_outside_or_blocked() {
    let g = small();
    let st = GridSettings::default();
    let mut ws = GridSearch::new();
    for algo in GridAlgorithm::ALL {
        let p = |ws: &mut GridSearch, g: &OccupancyGrid, s, t, st: &GridSettings| {
            ws.search(algo, g, s, t, st)
        };
        assert!(matches!(
            p(&mut ws, &g, (9, 0), (0, 0), &st),
            Err(Error::OutOfGrid { what: "start", .. })
        ));
        assert!(matches!(
            p(&mut ws, &g, (0, 0), (0, 3), &st),
            Err(Error::OutOfGrid { what: "goal", .. })
        ));
        assert!(matches!(
            p(&mut ws, &g, (2, 1), (0, 0), &st),
            Err(Error::BlockedCell { what: "start", .. })
        ));
        assert!(matches!(
            p(&mut ws, &g, (0, 0), (2, 2), &st),
            Err(Error::BlockedCell { what: "goal", .. })
        ));
    }
    assert!(matches!(
        NavigationFunction::compute(&g, (2, 0), &st),
        Err(Error::BlockedCell { .. })
    ));
    let nav = NavigationFunction::compute(&g, (0, 0), &st).unwrap();
    assert!(matches!(
        nav.descend(&g, (7, 7)),
        Err(Error::OutOfGrid { .. })
    ));
    assert!(matches!(
        DStarLite::new(&g, (0, 0), (2, 0), &st),
        Err(Error::BlockedCell { .. })
    ));
    // JPS refuses settings it does not implement; weights below 1 are refused.
    let four = GridSettings::with_connectivity(Connectivity::Four);
    assert!(matches!(
        ws.search(GridAlgorithm::Jps, &g, (0, 0), (1, 1), &four),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        ws.search(
            GridAlgorithm::Astar,
            &g,
            (0, 0),
            (1, 1),
            &GridSettings { weight: 0.5, ..st }
        ),
        Err(Error::InvalidArgument { .. })
    ));
    let mut g2 = g.clone();
    assert!(matches!(
        g2.set(5, 0, CellState::Free),
        Err(Error::OutOfGrid { .. })
    ));
}

#[test]
fn unreachable_goal_is_no_path() {
    let g = small();
    let st = GridSettings::default();
    let mut ws = GridSearch::new();
    let (s, t) = ((0, 0), (4, 2));
    for r in [
        ws.search(GridAlgorithm::Astar, &g, s, t, &st),
        ws.search(GridAlgorithm::Dijkstra, &g, s, t, &st),
        ws.search(GridAlgorithm::Bfs, &g, s, t, &st),
        ws.search(GridAlgorithm::Jps, &g, s, t, &st),
        ws.search(GridAlgorithm::Theta, &g, s, t, &st),
        ws.search(GridAlgorithm::LazyTheta, &g, s, t, &st),
        NavigationFunction::compute(&g, t, &st)
            .unwrap()
            .descend(&g, s),
        DStarLite::new(&g, s, t, &st).unwrap().plan(),
    ] {
        let e = r.unwrap_err();
        assert!(matches!(e, Error::NoPath { .. }), "{e}");
        assert_eq!(e.to_string(), "no path from cell (0, 0) to cell (4, 2)");
    }
    // The same workspace still answers a solvable query afterwards.
    assert_eq!(
        ws.search(GridAlgorithm::Astar, &g, (0, 0), (1, 2), &st)
            .unwrap()
            .length,
        1.0 + std::f64::consts::SQRT_2
    );
}

/// CRC-32 (IEEE) of `bytes`, for hand-made PNG chunks.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 {
                (c >> 1) ^ 0xEDB8_8320
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// A small PNG whose IHDR declares `w` x `h` grey pixels, followed by a
/// few bytes of (far too little) image data.
fn png_header(w: u32, h: u32) -> Vec<u8> {
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&w.to_be_bytes());
    ihdr.extend_from_slice(&h.to_be_bytes());
    ihdr.extend_from_slice(&[8, 0, 0, 0, 0]); // 8-bit grey, no interlace
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    for (kind, data) in [
        (&b"IHDR"[..], ihdr),
        (&b"IDAT"[..], vec![0x78, 0x9c, 0x63, 0, 0, 0, 1, 0, 1]),
        (&b"IEND"[..], Vec::new()),
    ] {
        let mut chunk = kind.to_vec();
        chunk.extend_from_slice(&data);
        png.extend_from_slice(&(data.len() as u32).to_be_bytes());
        png.extend_from_slice(&chunk);
        png.extend_from_slice(&crc32(&chunk).to_be_bytes());
    }
    png
}

#[test]
fn declared_image_dimensions_are_capped_before_decoding() {
    // Small files declaring 20000 x 20000 pixels (4e8 > 2^28 cells): refused
    // from the header, naming the file and the dimensions, without the
    // multi-GB allocation that decoding would make.
    let pgm = tmp("huge.pgm", b"P5\n20000 20000\n255\n\x00\x00\x00\x00");
    let png = tmp("huge.png", &png_header(20000, 20000));
    for p in [&pgm, &png] {
        let e = OccupancyGrid::from_file(p).unwrap_err().to_string();
        assert!(e.contains(&p.display().to_string()), "{e}");
        assert!(e.contains("20000x20000"), "{e}");
        assert!(e.contains("268435456"), "{e}");
    }
    // The same through a ROS map YAML.
    let yaml = tmp(
        "huge.yaml",
        b"image: huge.png\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n",
    );
    let e = OccupancyGrid::from_file(&yaml).unwrap_err().to_string();
    assert!(e.contains("20000x20000"), "{e}");
    // Moving AI header and the API constructor.
    let e =
        OccupancyGrid::from_movingai_str("type octile\nheight 20000\nwidth 20000\nmap\n", "m.map")
            .unwrap_err()
            .to_string();
    assert!(
        e.contains("m.map") && e.contains("20000x20000") && e.contains("268435456"),
        "{e}"
    );
    assert!(OccupancyGrid::new(1 << 20, 1 << 20).is_err());
    assert!(OccupancyGrid::new(usize::MAX, 2).is_err());
}

#[test]
fn map_files_must_be_regular_files() {
    // Directories (whatever their extension) and devices are refused by
    // what they are, naming the path, and never read.
    let scratch = tmp("dummy", b"").parent().unwrap().to_path_buf();
    let mut dirs = vec![maps_dir()];
    for name in ["d.map", "d.pgm", "d.png", "d.yaml", "d.txt"] {
        let d = scratch.join(name);
        std::fs::create_dir_all(&d).unwrap();
        dirs.push(d);
    }
    for d in &dirs {
        let e = OccupancyGrid::from_file(d).unwrap_err().to_string();
        assert!(e.contains(&d.display().to_string()), "{e}");
        assert!(e.contains("a directory"), "{e}");
    }
    let zero = "/dev/zero";
    for e in [
        OccupancyGrid::from_file(zero).unwrap_err(),
        OccupancyGrid::from_image(zero).unwrap_err(),
        OccupancyGrid::from_ros_yaml(zero).unwrap_err(),
        load_scenarios(zero).unwrap_err(),
        armplan::graph::NamedGraph::from_file(zero).unwrap_err(),
    ] {
        let e = e.to_string();
        assert!(e.contains(zero) && e.contains("not a regular file"), "{e}");
    }
    let e = armplan::graph::NamedGraph::from_file(maps_dir())
        .unwrap_err()
        .to_string();
    assert!(e.contains("a directory"), "{e}");
}

#[test]
fn scen_row_errors_name_the_line_and_the_row() {
    // Line 1 is the version, line 2 blank, line 3 fine, line 4 bad.
    let dir = tmp("dummy", b"").parent().unwrap().to_path_buf();
    let map = maps_dir().join("office.txt");
    let scen = tmp(
        "rows.scen",
        b"version 1\n\n0\toffice.txt\t40\t18\t2\t2\t3\t2\t1\n0\toffice.txt\t40\t18\t0\t0\t3\t2\t1\n",
    );
    let e = armplan::grid::movingai::evaluate_file(
        &scen,
        Some(&map),
        armplan::grid::GridAlgorithm::Astar,
        &GridSettings::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains(&scen.display().to_string()), "{e}");
    assert!(e.contains("line 4"), "{e}");
    assert!(e.contains("0\toffice.txt\t40\t18\t0\t0\t3\t2\t1"), "{e}");
    assert!(e.contains("not free"), "{e}");
    // A row for another map size.
    let scen = tmp(
        "size.scen",
        b"version 1\n0\toffice.txt\t40\t18\t2\t2\t3\t2\t1\n0\toffice.txt\t41\t18\t2\t2\t3\t2\t1\n",
    );
    let e = armplan::grid::movingai::evaluate_file(
        &scen,
        Some(&map),
        armplan::grid::GridAlgorithm::Astar,
        &GridSettings::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("line 3") && e.contains("41\t18") && e.contains("41x18"),
        "{e}"
    );
    let _ = dir;
}
