// Tests for this stage are being written.
