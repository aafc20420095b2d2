//! Kinematics of a serial chain in Product-of-Exponentials form.
