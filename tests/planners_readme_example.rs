//! The library examples of PLANNERS_README_SECTION.md, compiled and run
//! (the README's own blocks are doc tests once the section is pasted in).

#[test]
fn readme_example_1() -> armplan::Result<()> {
    use armplan::planners::{planner_by_name, Problem, Stop};
    use armplan::scene::{Setup, SetupOptions};
    use std::time::Duration;
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();

    let s = Setup::load("scenes/panda_shelf.toml", &SetupOptions::default())?;
    let q = &s.scene.queries[0];
    let problem = Problem::new(s.checker.clone(), q.start.clone(), q.goal.clone());
    let sol = planner_by_name("rrt-star", 1)?
        .solve(&problem, &Stop::after(Duration::from_millis(200)))?;
    assert!(sol.is_exact());
    let (_t, best_cost) = *sol.cost_history.last().unwrap(); // (time s, best cost rad)
    assert!(best_cost > 0.0);
    Ok(())
}

#[test]
fn readme_example_2() -> armplan::Result<()> {
    use armplan::planners::prm::Roadmap;
    use armplan::scene::{Setup, SetupOptions};
    use armplan::space::JointSpace;
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();

    let s = Setup::load("scenes/panda_table.toml", &SetupOptions::default())?;
    let space = JointSpace::of_robot(&s.robot);
    let roadmap = Roadmap::build(&space, &s.checker, 500, 1)?; // 500 valid nodes, seed 1
    let file = std::env::temp_dir().join("armplan-readme.roadmap.json");
    roadmap.save(&file)?;
    let mut roadmap = Roadmap::load(&file)?;
    for q in &s.scene.queries {
        let path = roadmap.query(&s.checker, &q.start, &q.goal)?; // Option<Vec<Vec<f64>>>
        if let Some(p) = path {
            assert_eq!((p.first(), p.last()), (Some(&q.start), Some(&q.goal)));
        }
    }
    Ok(())
}
