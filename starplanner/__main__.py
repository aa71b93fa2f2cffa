from starplanner.cli import main

raise SystemExit(main())
