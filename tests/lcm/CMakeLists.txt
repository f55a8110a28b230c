# LCM tests (filled in below)
