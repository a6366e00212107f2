# Scenes: EXR depth images, scene files, generators, ground truth (issue 3). No SystemC here.
