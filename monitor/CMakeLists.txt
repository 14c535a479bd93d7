# monitor/: det A, STFT spectra and figures as the hk_monitor library and the hk-monitor daemon.
# They arrive with issue 5 ("hk-monitor and the paper's four experiments").
