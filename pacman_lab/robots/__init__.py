"""Robot models written from the numbers of the consortium's public robot descriptions: URDF helpers (``urdf``), KUKA LWR 4+ (``lwr``),
the Vito dual-arm torso (``vito``), the DLR-HIT-II hand (``dlr_hit``), the Pisa/IIT SoftHand
(``softhand``) and Pinocchio kinematics (``kinematics``). Importing it imports neither SAPIEN
nor Pinocchio."""

from __future__ import annotations

from pathlib import Path


def write_all_urdfs() -> list[Path]:
    """(Re)write every robot URDF under ``assets/urdf`` (unchanged files are not touched)."""
    from pacman_lab.robots.dlr_hit import write_dlr_hit_urdf
    from pacman_lab.robots.lwr import write_lwr_urdf
    from pacman_lab.robots.softhand import write_softhand_urdf
    from pacman_lab.robots.vito import write_vito_urdf

    return [
        write_lwr_urdf(),
        write_vito_urdf(),
        write_dlr_hit_urdf(),
        write_softhand_urdf("right"),
        write_softhand_urdf("left"),
    ]
