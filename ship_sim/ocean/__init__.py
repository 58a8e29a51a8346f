"""The FFT ocean (thesis §2.2): dispersion, spectra, spreading, the height field, its sampler."""
