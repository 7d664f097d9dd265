//! Contact-law kernels: force laws for the explicit (soft-contact) solver, and the local
//! impulse laws of non-smooth contact dynamics ([`impulse`]).
//!
//! A law maps the kinematics of one contact ([`ContactState`]) and its history
//! ([`ContactHistory`]) to a force and a rolling torque ([`ContactResponse`]), with the energy
//! it stores and dissipates. Laws are plain structs, tested without a `World`.
//!
//! Built-in laws are composed by role, as in LAMMPS GRANULAR (`pair_style granular`):
//! a [`NormalSpec`] (Hooke, Hertz), a [`DampingSpec`] (mass–velocity, restitution),
//! a [`TangentialSpec`] (linear history spring, Mindlin) and a [`RollingSpec`]. A user law
//! implements [`ContactLaw`] and is registered by name in a [`LawRegistry`].

pub mod adhesion;
pub mod bond;
pub mod damping;
pub mod hertz;
pub mod impulse;
pub mod law;
pub mod mixing;
pub mod registry;
pub mod sliding_friction;
pub mod spec;
pub mod sphere_contact;

pub use bond::{
    advance_bond, bond_stiffness, bond_strain_energy, parallel_bond_stresses, BondIncrement,
    BondModel, BondState, BreakMode, ContactBond, ParallelBond,
};
pub use damping::{
    hertz_gamma_for_restitution, hertz_restitution, lsd_damping_ratio, lsd_restitution,
    thornton_gamma,
};
pub use impulse::{
    cohesion_for_work_of_adhesion, cohesive_work_of_adhesion, contacts_within_attraction,
    solve_local, solve_signorini_coulomb, Delassus, ImpulseLaw, ImpulseLawError, Local,
    LocalProblem, LocalStatus,
};
pub use law::{
    build_law, ComposedLaw, ContactEnergy, ContactHistory, ContactLaw, ContactResponse,
    ContactState, StiffnessEstimate,
};
pub use mixing::{mix_geometric, MixingRule};
pub use registry::{CustomLawSpec, LawError, LawRegistry, PairContext};
pub use sliding_friction::{SlidingFriction, SlidingState};
pub use spec::{DampingSpec, LawSpec, NormalSpec, RollingSpec, TangentialSpec};
pub use sphere_contact::{
    dmt_pull_off_force, hertz_sphere_force, work_of_adhesion_dmt, work_of_adhesion_jkr,
    SphereContact, SphereHistory,
};
