//! The kernels as a library consumer uses them, with no optional feature (the dependency line
//! `flexspace = { version = "…", default-features = false }`): a chain of masses and springs
//! (CAREX 4.3) checked for structural and numerical controllability, an LQR designed on it, the
//! eigenvalues of its closed loop by strongly connected blocks, and the lowest modes of a small
//! frame lattice.
//!
//! `cargo run --release --no-default-features --example kernels`

use flexspace::control::carex::spring_mass_dashpot_chain;
use flexspace::control::{care, controllability, CareOptions, ControllabilityOptions};
use flexspace::fe::eigen::{lowest_modes, ModeOptions};
use flexspace::fe::{lattice_model, LATTICE_SECTION};
use flexspace::linalg::{eigenvalues_by_blocks, sparse_from_dense, EigOptions};
use flexspace::structure::{structural_controllability, Pattern};

fn main() -> Result<(), flexspace::Error> {
    // ten masses joined by springs, dampers to ground, forces on the first and the last
    let (a, b) = spring_mass_dashpot_chain(10, 4.0, 1.0, 4.0)?;
    let n = a.nrows();

    // structure: which entries are nonzero is enough for Lin's test
    let pa = Pattern::from_dense(a.as_ref(), 0.0)?;
    let pb = Pattern::from_dense(b.as_ref(), 0.0)?;
    let s = structural_controllability(&pa, &pb)?;
    println!(
        "structurally controllable: {} (term rank [A B] = {} of {n})",
        s.controllable, s.term_rank_ab
    );

    // numbers: the orthogonal staircase, every rank decision audited
    let c = controllability(a.as_ref(), b.as_ref(), &ControllabilityOptions::default())?;
    println!(
        "numerically controllable: {} (stairs {:?}, decided by {})",
        c.controllable, c.stairs, c.verdict_from
    );

    // LQR with Q = I, R = I: the stabilizing Riccati solution and its evidence
    let q = faer::Mat::<f64>::identity(n, n);
    let r = faer::Mat::<f64>::identity(b.ncols(), b.ncols());
    let lqr = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        None,
        &CareOptions::default(),
    )?;
    let slowest = lqr
        .closed_loop_eigenvalues
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    println!(
        "LQR: relative residual {:.1e} after {} sign iterations and {} Newton steps; slowest closed-loop pole Re = {slowest:.4}",
        lqr.relative_residual,
        lqr.sign_iterations,
        lqr.newton_steps.len()
    );

    // the closed loop's eigenvalues by its strongly connected blocks (one block here)
    let acl = &a - &b * &lqr.k;
    let e = eigenvalues_by_blocks(
        sparse_from_dense(acl.as_ref()).as_ref(),
        &EigOptions::default(),
    )?;
    println!(
        "closed loop: {} blocks, {} eigenvalues, all with Re < 0: {}",
        e.blocks.len(),
        e.all().len(),
        e.all().iter().all(|z| z.re < 0.0)
    );

    // finite elements: the six rigid-body and the first elastic modes of a free-free lattice
    let model = lattice_model(2, 2, 9, 1.0, LATTICE_SECTION);
    let asm = model.assemble()?;
    let modes = lowest_modes(&asm.k, &asm.m, 8, &ModeOptions::default())?;
    println!(
        "frame lattice: {} dof; omega (rad/s) {:.3?}",
        asm.dofs.len(),
        modes.frequencies
    );
    Ok(())
}
