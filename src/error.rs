//! What the errors of several modules name: the rigid-body motion without mass and the quantity
//! that left double precision. Each error type lives beside the code that raises it — the
//! model's in [`crate::model::error`], [`crate::solver::SolveError`],
//! [`crate::exact::NoExact`], [`crate::basis::BasisError`], [`crate::reference::FemError`],
//! [`crate::nastran::DeckError`] and [`crate::flutter::FlutterError`] — carries what went wrong
//! as data, and `Display`s as the one-line message people read. The command line and the
//! workbench show them at their edge (the command line renames setting fields to its flags,
//! see `src/cli/mod.rs`).

use std::fmt;

/// A rigid-body motion of the airplane, as an error names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RigidMotion {
    /// Vertical translation (`a0`).
    Heave,
    /// Pitch of the fuselage with the root twist (`b0`, and the root slope it moves).
    Pitch,
    /// Roll of the fuselage with the root slope (`ā0`, and the root twist it moves).
    Roll,
    /// A combination of heave and pitch.
    HeaveAndPitch,
    /// The combination of heave and pitch the suspension spring does not restrain.
    FreeOfSpring,
}

impl fmt::Display for RigidMotion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            RigidMotion::Heave => "heave",
            RigidMotion::Pitch => "pitch",
            RigidMotion::Roll => "roll",
            RigidMotion::HeaveAndPitch => "a combination of heave and pitch",
            RigidMotion::FreeOfSpring => {
                "the combination of heave and pitch that the suspension spring leaves free"
            }
        })
    }
}

/// A computed quantity, as an error names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    MassMatrix,
    StiffnessMatrix,
    /// The elastic pencil in flexibility form.
    Flexibility,
    Frequency,
    ModeShape,
    Determinant,
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Quantity::MassMatrix => "the mass matrix",
            Quantity::StiffnessMatrix => "the stiffness matrix",
            Quantity::Flexibility => "the flexibility matrix",
            Quantity::Frequency => "a natural frequency",
            Quantity::ModeShape => "a mode shape",
            Quantity::Determinant => "the determinant D(omega)",
        })
    }
}
