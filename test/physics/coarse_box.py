"""The coarse-box Capytaine set-up shared by test_cummins_decay.py and test_froude_krylov.py.

The builtin box (10 x 4 x 2 m, draft 1 m) as a coarse panel mesh with a lid against irregular
frequencies, ship_sim's own mass, centre of mass and inertia, and the stiffness of its
waterplane; radiation at :data:`OMEGAS` and infinity, diffraction at the given headings.
"""
import numpy as np

RHO = 1020.0
G = 9.8
#: Radiation frequencies (rad/s) of the coarse solve, and the panel grid of the box.
OMEGAS = np.linspace(0.2, 3.6, 18)
RESOLUTION = (14, 6, 4)


def box_stiffness(hull):
    """C of the floating box from its waterplane (Archimedes; the coarse BEM mesh's own
    estimate is 5 % low in roll): rho g (A_wp; I_wp + V (z_B - z_G)) about the COM."""
    length, beam, draft = 10.0, 4.0, 1.0
    volume = hull.total_mass / RHO
    lever = -0.5 * draft - float(hull.center_of_mass[2])        # z_B - z_G, waterline z = 0
    stiffness = np.zeros((6, 6))
    stiffness[2, 2] = RHO * G * length * beam
    stiffness[3, 3] = RHO * G * (length * beam ** 3 / 12.0 + volume * lever)
    stiffness[4, 4] = RHO * G * (beam * length ** 3 / 12.0 + volume * lever)
    return stiffness


def solve_box(cpt, hull, headings=()):
    """Capytaine's dataset of the box: radiation at OMEGAS and infinity, diffraction at
    ``headings``, with ship_sim's mass, centre of mass and inertia (``cpt`` the module)."""
    cpt.set_logging('ERROR')
    mesh = cpt.mesh_parallelepiped(size=(10.0, 4.0, 2.0), resolution=RESOLUTION,
                                   center=(0.0, 0.0, 0.0))
    lid = mesh.generate_lid(z=-0.01)          # against irregular frequencies
    com = np.asarray(hull.center_of_mass, float)
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid,
                            dofs=cpt.rigid_body_dofs(rotation_center=com),
                            center_of_mass=com, mass=hull.total_mass).immersed_part()
    inertia = np.zeros((6, 6))
    inertia[:3, :3] = hull.total_mass * np.eye(3)
    inertia[3:, 3:] = hull.inertia
    body.inertia_matrix = body.add_dofs_labels_to_matrix(inertia)
    body.hydrostatic_stiffness = body.add_dofs_labels_to_matrix(box_stiffness(hull))
    problems = [cpt.RadiationProblem(body=body, radiating_dof=dof, omega=w, rho=RHO, g=G)
                for dof in body.dofs for w in list(OMEGAS) + [np.inf]]
    problems += [cpt.DiffractionProblem(body=body, wave_direction=beta, omega=w, rho=RHO, g=G)
                 for beta in headings for w in OMEGAS]
    return cpt.assemble_dataset(cpt.BEMSolver().solve_all(problems, progress_bar=False))
