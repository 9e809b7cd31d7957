//! All 700 MotionBenchMaker Panda problems load; exactly one endpoint is invalid.

use crate::common;

use std::path::PathBuf;

use armplan::collision::{Contact, StateChecker};
use armplan::scene::{moveit, Scene, Setup, SetupOptions};

const SETS: [&str; 7] = [
    "table_pick",
    "table_under_pick",
    "box",
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "cage",
];

fn opts() -> SetupOptions {
    let mbm = common::shared_path("benchmarks/mbm/panda");
    SetupOptions {
        robot: Some(PathBuf::from(format!("{mbm}/panda_spherized.urdf"))),
        srdf: Some(PathBuf::from(format!("{mbm}/panda.srdf"))),
        group: Some("panda_arm".into()),
        ..Default::default()
    }
}

#[test]
fn all_700_problems_load_and_exactly_one_endpoint_is_invalid() {
    let Some(mbm) = common::data("benchmarks/mbm/panda") else {
        return;
    };
    let mut invalid = Vec::new();
    let mut n = 0;
    for set in SETS {
        for i in 1..=100 {
            let dir = format!("{mbm}/problems/{set}_panda");
            let scene = Scene::load(format!("{dir}/scene{i:04}.yaml")).unwrap();
            assert!(!scene.obstacles.is_empty());
            let setup = Setup::new(scene, &opts()).unwrap();
            assert_eq!(setup.robot.dof(), 7);
            let req = moveit::load_motion_plan_request(
                &PathBuf::from(format!("{dir}/request{i:04}.yaml")),
                &setup.robot,
            )
            .unwrap();
            assert_eq!(req.group.as_deref(), Some("panda_arm"));
            for (which, q) in [("start", &req.query.start), ("goal", &req.query.goal)] {
                if !setup.checker.is_valid(q) {
                    let contacts = setup.checker.contacts(q).unwrap();
                    invalid.push((set, i, which, contacts));
                }
            }
            n += 1;
        }
    }
    assert_eq!(n, 700);
    assert_eq!(invalid.len(), 1, "{invalid:?}");
    let (set, i, which, contacts) = &invalid[0];
    assert_eq!((*set, *i, *which), ("table_pick", 41, "goal"));
    assert!(
        contacts.contains(&Contact::World {
            link: "panda_hand".into(),
            obstacle: "Object3".into()
        }),
        "{contacts:?}"
    );
}
